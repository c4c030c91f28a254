#!/usr/bin/env python3
"""The ladder: the course scene (the built-in teapot, 256 x 256, course camera)
traced by brute force, by the assignment's tree, and by the tree with each of
the assignment's remarks switched on in turn, up to the fastest preset; then
the benchmark's quickest tree, step by step.

Runs build/kdtrace for each step, prints a Markdown table and, with --readme,
writes it into README.md between the ladder markers.

    scripts/ladder.py [--readme] [--rounds N]
"""

import argparse
import json
import os
import random
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
KDTRACE = os.path.join(ROOT, "build", "kdtrace")
BEGIN, END = "<!-- ladder:begin -->", "<!-- ladder:end -->"

# Each step adds one option to the one before (kd starts as the classic tree).
STEPS = [
    ("brute force", ["--accel", "brute"]),
    ("classic (assignment)", ["--accel", "classic"]),
    ("+ ordered traversal", ["--accel", "kd", "--traversal", "ordered"]),
    ("+ tight bounds", ["--accel", "kd", "--traversal", "ordered", "--bounds", "tight"]),
    ("+ both children, mailbox", ["--accel", "kd", "--traversal", "ordered", "--bounds", "tight",
                                  "--straddle", "both"]),
    ("+ clipping (perfect splits)", ["--accel", "kd", "--traversal", "ordered", "--bounds", "tight",
                                     "--straddle", "clip"]),
    ("+ SAH (leaf size 1)", ["--accel", "kd", "--traversal", "ordered", "--bounds", "tight",
                             "--straddle", "clip", "--split", "sah", "--leaf-size", "1"]),
    ("fast", ["--accel", "fast"]),
]
# What the target of 3 tests per hit costs in trace time, and what a trace
# gains from tests made for SIMD: fast without its refinement beyond the
# greedy SAH and with a larger empty bonus, then with Möller-Trumbore's
# test, then with leaves as blocks of four and eight triangles tested at
# once, then with the SAH costing a block's test as two traversal steps
# (the quickest preset's cost on small scenes such as this one), then with
# the upper levels binned for a quicker build, then with leaf clusters,
# the ropes between the cells above them and the face diagonals' slabs,
# then with the SAH weighing the shadow rays that start on the surface,
# then with groups of clusters: the last is the benchmark's tree
# (quickest).
QUICKEST = ["--accel", "fast", "--termination-factor", "1", "--extra-depth", "0", "--empty-bonus", "0.3"]
BLOCKS = QUICKEST + ["--test", "moller-trumbore", "--leaf-blocks", "8"]
COSTED = BLOCKS + ["--intersection-cost", "2"]
CLUSTERS = COSTED + ["--binned-above", "1024", "--leaf-clusters", "32"]
TRADE_OFFS = [
    ("greedy: fast, termination factor 1, no extra depth, empty bonus 0.3", QUICKEST),
    ("+ Möller-Trumbore test", QUICKEST + ["--test", "moller-trumbore"]),
    ("+ leaf blocks of 4 (SSE)", QUICKEST + ["--test", "moller-trumbore", "--leaf-blocks", "4"]),
    ("+ leaf blocks of 8 (AVX)", BLOCKS),
    ("+ a block's test costed as two steps", COSTED),
    ("+ nodes of 1024 triangles or more binned", COSTED + ["--binned-above", "1024"]),
    ("+ leaf clusters of 32", CLUSTERS),
    ("+ ropes between the cells above them", CLUSTERS + ["--ropes", "1"]),
    ("+ face diagonals' slabs", CLUSTERS + ["--ropes", "1", "--diagonal-slabs", "1"]),
    ("+ shadow rays' origins in the SAH",
     CLUSTERS + ["--ropes", "1", "--diagonal-slabs", "1", "--origin-weight", "0.5"]),
    ("+ groups of up to 16 clusters: quickest (bench)",
     CLUSTERS + ["--ropes", "1", "--diagonal-slabs", "1", "--origin-weight", "0.5", "--cluster-groups", "16"]),
]


def cpu_name():
    with open("/proc/cpuinfo") as cpuinfo:
        for line in cpuinfo:
            if line.startswith("model name"):
                return "%s, %d cores" % (line.split(":", 1)[1].strip(), os.cpu_count())
    return "unknown CPU"


def measure(arguments, repeat, directory):
    stats = os.path.join(directory, "stats.json")
    command = [KDTRACE, "render", "--threads", "1", "--build-threads", "1", "--repeat", str(repeat), "--stats-json", stats,
               "-o", os.path.join(directory, "image.png")] + arguments
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit("ladder.py: %s failed:\n%s" % (" ".join(command), result.stderr))
    with open(stats) as f:
        return json.load(f)


def table(rows):
    brute_ms = rows[0][1]["trace_seconds"] * 1000
    lines = ["| step | intersection tests | tests per ray | tests per hit | steps per ray | tree KiB | build ms | "
             "trace ms | speed-up |",
             "|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for name, s in rows:
        rays = s["primary_rays"] + s["shadow_rays"]
        hits = s["hits"] + s["occluded"]
        trace_ms = s["trace_seconds"] * 1000
        lines.append("| %s | %s | %.2f | %.2f | %.2f | %s | %.1f | %.1f | %.0fx |" % (
            name, "{:,}".format(s["intersection_tests"]), s["intersection_tests"] / rays,
            s["intersection_tests"] / hits, s["traversal_steps"] / rays, "{:,}".format(s["tree_bytes"] // 1024),
            s["build_seconds"] * 1000, trace_ms, brute_ms / trace_ms))
    fast = dict(rows)["fast"]
    lines += ["", "Tests per ray count primary and shadow rays together; tests per hit divide them by the hits "
              "and occluded shadow rays (%s), the target's measure: fast needs %.2f (target: at most 3)." % (
                  "{:,}".format(fast["hits"] + fast["occluded"]),
                  fast["intersection_tests"] / (fast["hits"] + fast["occluded"]))]
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--readme", action="store_true", help="write the table into README.md")
    parser.add_argument("--rounds", type=int, default=5,
                        help="rounds over all steps, each in an order of its own, so that the machine's "
                             "changing load spreads over all of them; each round times 3 traces per step "
                             "(brute force: one round)")
    arguments = parser.parse_args()
    if not os.access(KDTRACE, os.X_OK):
        sys.exit("ladder.py: build/kdtrace is missing: run scripts/setup first")
    steps = STEPS + TRADE_OFFS
    times = {name: [] for name, _ in steps}
    stats = {}
    with tempfile.TemporaryDirectory() as directory:
        for round_number in range(arguments.rounds):
            # Each round in an order of its own: on a shared machine the
            # speed can change in a rhythm of its own, which a fixed order
            # would lay on the same steps round after round.
            order = list(steps) if round_number == 0 else random.Random(round_number).sample(steps, len(steps))
            for name, options in order:
                if "brute" in options and round_number > 0:
                    continue
                s = measure(options, 3, directory)
                times[name].append(s["trace_seconds"])
                stats.setdefault(name, s)
            print("measured: round %d" % (round_number + 1), file=sys.stderr)
    rows = [(name, stats[name]) for name, _ in steps]
    # The least of the rounds, not their median: on this kind of shared
    # machine a process's trace times fall into a quick mode and a slow one
    # (the same tree about a third slower while a neighbour thrashes the
    # core's caches, which the bench's cache probe shows: the performance
    # log, stop 36), and the median of a few rounds lands in either, from
    # step to step.
    for name, s in rows:
        s["trace_seconds"] = min(times[name])
    text = ("Measured on %s, one thread; trace times are the least over %d rounds of the steps, each round in "
            "an order of its own, each time the median of 3 traces (brute force: one round).\n\n%s"
            % (cpu_name(), arguments.rounds, table(rows)))
    print(text)
    if arguments.readme:
        readme_path = os.path.join(ROOT, "README.md")
        with open(readme_path) as f:
            readme = f.read()
        if BEGIN not in readme or END not in readme:
            sys.exit("ladder.py: README.md lacks the ladder markers")
        readme = re.sub(re.escape(BEGIN) + ".*?" + re.escape(END),
                        lambda _: BEGIN + "\n" + text + "\n" + END, readme, flags=re.S)
        with open(readme_path + ".part", "w") as f:
            f.write(readme)
        os.replace(readme_path + ".part", readme_path)


if __name__ == "__main__":
    main()
