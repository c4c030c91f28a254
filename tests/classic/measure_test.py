#!/usr/bin/env python3
"""classic/measure.py on a small image: it builds with the assignment's
command lines, counts consistently and reports every function of kdtree.cc."""

import os
import re
import subprocess
import sys
import tempfile
import unittest

CLASSIC = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "classic")


def run_measure(language, report):
    return subprocess.run([sys.executable, os.path.join(CLASSIC, "measure.py"), "--runs", "2",
                           "--width", "24", "--height", "24", "--lang", language,
                           "--report", report], capture_output=True, text=True)


class MeasureTest(unittest.TestCase):
    def test_reports_in_both_languages(self):
        with open(os.path.join(CLASSIC, "kdtree.cc")) as source:
            functions = re.findall(r"^\S.*?(\w+::\w+)\(", source.read(), re.MULTILINE)
        self.assertEqual(len(functions), 7)
        with tempfile.TemporaryDirectory() as directory:
            for language, heading in (("de", "Schnittpunkttests"), ("en", "Intersection tests")):
                report = os.path.join(directory, language + ".md")
                result = run_measure(language, report)
                self.assertEqual(result.returncode, 0, result.stderr)
                text = open(report).read()
                self.assertIn(heading, text)
                self.assertEqual(text.count("```cpp"), 7)
                for function in functions:
                    self.assertIn(function + "(", text)
                # The summary on stdout has one row per build with its counts.
                rows = [line.split() for line in result.stdout.splitlines()[1:]]
                self.assertEqual([row[0] for row in rows], ["brute", "kdtree", "plain"])
                brute, tree, plain = (int(row[4]) for row in rows)
                self.assertEqual(brute, plain)
                self.assertLess(tree, brute)

    def test_missing_scene_is_a_clear_error(self):
        result = subprocess.run([sys.executable, os.path.join(CLASSIC, "measure.py"),
                                 "--scene", "/nonexistent.obj"], capture_output=True, text=True)
        self.assertNotEqual(result.returncode, 0)
        self.assertEqual(result.stderr.strip(), "measure.py: /nonexistent.obj: no such file")


if __name__ == "__main__":
    unittest.main()
