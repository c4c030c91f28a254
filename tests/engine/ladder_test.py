#!/usr/bin/env python3
"""scripts/ladder.py's rungs, the one list of them: each rung renders the
course image brute force renders, with each of the tests the leaves may use;
and the last row is the bench's tree: the options the row lists trace the
course image with the options and counts of `--accel quickest --test
moller-trumbore`, so that the README's ladder ends where the benchmark begins.

    ladder_test.py KDTRACE   (the kdtrace binary to run)"""

import importlib.util
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
SPEC = importlib.util.spec_from_file_location("ladder", os.path.join(ROOT, "scripts", "ladder.py"))
ladder = importlib.util.module_from_spec(SPEC)
SPEC.loader.exec_module(ladder)

# What the two traces must share: the tree, the image's rays and the work.
COUNTS = ["nodes", "leaves", "max_depth", "tree_references", "tree_bytes", "leaf_clusters", "cluster_nodes",
          "primary_rays", "shadow_rays", "hits", "occluded", "intersection_tests", "intersections_found",
          "traversal_steps", "leaves_visited", "cluster_box_blocks"]


# The ray/triangle tests every rung is checked with (the rungs' own choice of
# test set aside): the course's, the watertight one and the one the leaf
# blocks use.
TESTS = ["optimized", "watertight", "moller-trumbore"]


def without_test(options):
    """The rung's options without its choice of ray/triangle test."""
    kept = []
    skip = False
    for option in options:
        if skip:
            skip = False
        elif option == "--test":
            skip = True
        else:
            kept.append(option)
    return kept


def render_image(options, directory):
    """The course image's pixels (binary PPM) as the options render it."""
    image = os.path.join(directory, "image.ppm")
    result = subprocess.run([ladder.KDTRACE, "render", "-o", image] + options, capture_output=True, text=True)
    if result.returncode != 0:
        raise AssertionError("%s failed: %s" % (" ".join(options), result.stderr))
    with open(image, "rb") as f:
        return f.read()


class LadderTest(unittest.TestCase):
    def test_every_rung_renders_brute_forces_image(self):
        # Set apart from its test, the Möller-Trumbore rung is the one before it.
        rungs = []
        for name, options in ladder.STEPS + ladder.TRADE_OFFS:
            options = without_test(options)
            if "brute" not in options and options not in [o for _, o in rungs]:
                rungs.append((name, options))
        self.assertGreater(len(rungs), 15)
        with tempfile.TemporaryDirectory() as directory:
            for test in TESTS:
                brute = render_image(["--accel", "brute", "--test", test], directory)
                self.assertGreater(len(brute), 256 * 256 * 3)
                for name, options in rungs:
                    with self.subTest(rung=name, test=test):
                        image = render_image(options + ["--test", test], directory)
                        self.assertTrue(image == brute, "the image differs from brute force's")

    def test_the_last_row_is_the_quickest_preset(self):
        name, options = ladder.TRADE_OFFS[-1]
        self.assertIn("quickest", name)
        self.assertNotIn("quickest", options)
        with tempfile.TemporaryDirectory() as directory:
            row = ladder.measure(options, 1, directory)
            preset = ladder.measure(["--accel", "quickest", "--test", "moller-trumbore"], 1, directory)
        self.assertEqual(row["intersection_test"], preset["intersection_test"])
        # The options alike but for the preset's name.
        row_options = dict(row["accelerator"], name=None)
        preset_options = dict(preset["accelerator"], name=None)
        self.assertEqual(row_options, preset_options)
        for key in COUNTS:
            self.assertEqual(row[key], preset[key], key)
        self.assertGreater(preset["intersection_tests"], 0)


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    ladder.KDTRACE = os.path.abspath(sys.argv.pop(1))
    unittest.main()
