#!/usr/bin/env python3
"""Parts 2 and 3 of the assignment, automated.

Compiles the classic program with the assignment's exact command lines (brute
force and k-d tree, both with the optimised test, and brute force with the
plain test for comparison), runs each build five times on teapot.obj at
256 x 256, prints mean, minimum and maximum time and the counts, and writes
the report section the assignment asks for: the source code of the functions
in kdtree.cc (read from the file, so it never drifts) and a table comparing
run times, intersection tests and intersections found.

    python3 measure.py                 # German report, report.de.md
    python3 measure.py --lang en       # English report, report.en.md
"""

import argparse
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCES = ["raytracer.cc", "statistics.cc", "kdtree.cc"]
BASE_COMMAND = ["g++", "-Wall", "-pedantic", "-std=c++11", "-march=native",
                "-mfpmath=sse", "-msse", "-O3"]


class Build:
    """One build of the program: its name and the -D options of its command line."""

    def __init__(self, key, defines):
        self.key = key
        self.command = BASE_COMMAND + defines + SOURCES
        self.times = []
        self.tests = None
        self.found = None


BUILDS = [
    Build("brute", ["-D", "OPTIMIZED_INTERSECTS"]),
    Build("kdtree", ["-D", "OPTIMIZED_INTERSECTS", "-D", "USE_KDTREE"]),
    Build("plain", []),
]

TEXT = {
    "de": {
        "title": "Aufgabe k-d-Baum",
        "source": "Quelltext der Funktionen in `kdtree.cc`",
        "measurements": "Messungen",
        "setup": ("Jedes Programm wurde mit der Befehlszeile der Aufgabe übersetzt und {runs}-mal "
                  "für `{scene}` mit {width} mal {height} Pixeln ausgeführt (Option `--no_ppm`). "
                  "Die Laufzeit ist die vom Programm gemessene Raytracing-Zeit einschließlich "
                  "des Aufbaus des k-d-Baums."),
        "machine": "Rechner: {cpu}; Compiler: {compiler}.",
        "columns": ["", "Brute force (optimierter Test)", "k-d-Baum (optimierter Test)",
                    "Brute force (einfacher Test)"],
        "rows": ["Laufzeit, Mittel aus {runs} (s)", "Laufzeit, Minimum / Maximum (s)",
                 "Schnittpunkttests", "gefundene Schnittpunkte"],
        "summary": ("Der k-d-Baum braucht {tests_ratio} der Schnittpunkttests und {time_ratio} "
                    "der Laufzeit der Brute-force-Suche (Beschleunigung {speedup}). Die Schattenstrahlen "
                    "laufen wie im Programm des Kurses weiter durch die Brute-force-Schleife; sie "
                    "machen den größten Teil der verbleibenden Tests aus."),
        "commands": "Befehlszeilen",
    },
    "en": {
        "title": "Assignment: k-d tree",
        "source": "Source code of the functions in `kdtree.cc`",
        "measurements": "Measurements",
        "setup": ("Each program was compiled with the assignment's command line and run {runs} "
                  "times on `{scene}` at {width} x {height} pixels (option `--no_ppm`). The run "
                  "time is the ray tracing time the program measures, including the build of "
                  "the k-d tree."),
        "machine": "Machine: {cpu}; compiler: {compiler}.",
        "columns": ["", "Brute force (optimised test)", "k-d tree (optimised test)",
                    "Brute force (plain test)"],
        "rows": ["Run time, mean of {runs} (s)", "Run time, minimum / maximum (s)",
                 "Intersection tests", "Intersections found"],
        "summary": ("The k-d tree needs {tests_ratio} of the intersection tests and {time_ratio} "
                    "of the run time of brute force (a speed-up of {speedup}). Shadow rays still "
                    "go through the brute-force loop, as in the course's program; they account "
                    "for most of the remaining tests."),
        "commands": "Command lines",
    },
}


def fail(message):
    print("measure.py: " + message, file=sys.stderr)
    sys.exit(1)


def cpu_name():
    try:
        with open("/proc/cpuinfo") as cpuinfo:
            for line in cpuinfo:
                if line.startswith("model name"):
                    return "%s (%d cores)" % (line.split(":", 1)[1].strip(), os.cpu_count())
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def compiler_version():
    output = subprocess.run(["g++", "--version"], capture_output=True, text=True).stdout
    return output.splitlines()[0] if output else "g++"


def compile_build(build, directory):
    """Compiles with the exact command line; returns the binary's path."""
    result = subprocess.run(build.command, cwd=directory, capture_output=True, text=True)
    if result.returncode != 0 or result.stderr.strip():
        fail("'%s' failed or warned:\n%s" % (" ".join(build.command), result.stderr))
    binary = os.path.join(directory, build.key)
    os.rename(os.path.join(directory, "a.out"), binary)
    return binary


def figure(text, name):
    match = re.search(re.escape(name) + r":\s*([0-9.]+)", text)
    if not match:
        fail("the program's output lacks '%s':\n%s" % (name, text))
    return match.group(1)


def run_once(build, binary, directory, scene, width, height):
    result = subprocess.run([binary, "--file", scene, "--width", str(width), "--height",
                             str(height), "--no_ppm", "-o", build.key + ".bmp"],
                            cwd=directory, capture_output=True, text=True)
    if result.returncode != 0:
        fail("%s failed:\n%s" % (build.key, result.stderr))
    build.times.append(float(figure(result.stderr, "ray tracing time")))
    tests = int(figure(result.stderr, "ray/triangle intersection tests"))
    found = int(figure(result.stderr, "ray/triangle intersections found"))
    if build.tests is not None and (tests, found) != (build.tests, build.found):
        fail("%s counted differently in two runs" % build.key)
    build.tests, build.found = tests, found


def measure(arguments, directory):
    binaries = {build.key: compile_build(build, directory) for build in BUILDS}
    # The builds take turns, so that a change in the machine's load spreads
    # over all of them instead of falling on one.
    for run in range(arguments.runs):
        for build in BUILDS:
            run_once(build, binaries[build.key], directory, arguments.scene, arguments.width,
                     arguments.height)
            print("run %d/%d %-7s %.3f s" % (run + 1, arguments.runs, build.key, build.times[-1]),
                  file=sys.stderr)


def top_level_functions(source):
    """The function definitions of a C++ file: from a signature at the start of
    a line to the closing brace at the start of a line."""
    functions, current = [], None
    for line in source.splitlines():
        if current is None:
            if re.match(r"^[A-Za-z_][\w:<>,* &]*\s[\w:*&]*\w+::\w+\(", line):
                current = [line]
        else:
            current.append(line)
            if line.startswith("}"):
                functions.append("\n".join(current))
                current = None
    return functions


def number(value, language, decimals=0):
    text = "{:,.{}f}".format(value, decimals)
    if language == "de":
        text = text.replace(",", "_").replace(".", ",").replace("_", ".")
    return text


def percent(ratio, language):
    return number(100 * ratio, language, 1) + " %"


def report(arguments, language):
    text = TEXT[language]
    brute, tree, plain = BUILDS
    values = {build.key: build for build in BUILDS}
    lines = ["## " + text["title"], "", "### " + text["source"], ""]
    with open(os.path.join(HERE, "kdtree.cc")) as source:
        for function in top_level_functions(source.read()):
            lines += ["```cpp", function, "```", ""]
    lines += ["### " + text["measurements"], "",
              text["setup"].format(runs=arguments.runs, scene=os.path.basename(arguments.scene),
                                   width=arguments.width, height=arguments.height),
              "", text["machine"].format(cpu=cpu_name(), compiler=compiler_version()), ""]
    columns = text["columns"]
    lines.append("| " + " | ".join(columns) + " |")
    lines.append("|" + "---|" + "---:|" * (len(columns) - 1))
    rows = [
        [number(statistics.mean(b.times), language, 3) for b in BUILDS],
        ["%s / %s" % (number(min(b.times), language, 3), number(max(b.times), language, 3))
         for b in BUILDS],
        [number(b.tests, language) for b in BUILDS],
        [number(b.found, language) for b in BUILDS],
    ]
    for name, row in zip(text["rows"], rows):
        lines.append("| " + name.format(runs=arguments.runs) + " | " + " | ".join(row) + " |")
    time_ratio = statistics.mean(tree.times) / statistics.mean(brute.times)
    lines += ["", text["summary"].format(
        tests_ratio=percent(tree.tests / brute.tests, language),
        time_ratio=percent(time_ratio, language),
        speedup=number(1 / time_ratio, language, 1) + "x"), ""]
    lines += ["### " + text["commands"], "", "```"]
    lines += [" ".join(build.command) for build in (values["brute"], values["kdtree"])]
    lines += ["```", ""]
    return "\n".join(lines)


def print_summary():
    print("%-8s %10s %10s %10s %15s %10s" % ("build", "mean s", "min s", "max s", "tests", "found"))
    for build in BUILDS:
        print("%-8s %10.3f %10.3f %10.3f %15d %10d" % (
            build.key, statistics.mean(build.times), min(build.times), max(build.times),
            build.tests, build.found))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--lang", choices=sorted(TEXT), default="de",
                        help="language of the report (default: de, as the assignment)")
    parser.add_argument("--runs", type=int, default=5, help="runs of each build (default: 5)")
    parser.add_argument("--scene", default=os.path.join(HERE, "teapot.obj"),
                        help="OBJ scene (default: teapot.obj beside this script)")
    parser.add_argument("--width", type=int, default=256)
    parser.add_argument("--height", type=int, default=256)
    parser.add_argument("--report", help="Markdown file to write (default: report.LANG.md here)")
    arguments = parser.parse_args()
    if arguments.runs < 1 or arguments.width < 1 or arguments.height < 1:
        fail("--runs, --width and --height must be positive")
    arguments.scene = os.path.abspath(arguments.scene)
    if not os.path.isfile(arguments.scene):
        fail(arguments.scene + ": no such file")
    report_path = arguments.report or os.path.join(HERE, "report.%s.md" % arguments.lang)
    with tempfile.TemporaryDirectory(prefix="kdtrace-classic-") as directory:
        for name in SOURCES + ["kdtree.h", "triangle.h", "math.h", "statistics.h"]:
            shutil.copy(os.path.join(HERE, name), directory)
        measure(arguments, directory)
    print_summary()
    partial = report_path + ".part"
    with open(partial, "w") as out:
        out.write(report(arguments, arguments.lang))
    os.replace(partial, report_path)
    print("report written to " + report_path, file=sys.stderr)


if __name__ == "__main__":
    main()
