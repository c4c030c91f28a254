#!/usr/bin/env python3
"""scripts/ladder.py's last row is the bench's tree: the options the row
lists trace the course image with the options and counts of
`--accel quickest --test moller-trumbore`, so that the README's ladder ends
where the benchmark begins.

    ladder_test.py KDTRACE   (the kdtrace binary to run)"""

import importlib.util
import os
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


class LadderTest(unittest.TestCase):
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
