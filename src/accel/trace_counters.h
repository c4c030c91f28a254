#pragma once
// Exact counts of the work a trace does. Counting is a compile-time choice:
// Counter<false> has the same members, all doing nothing, so that an
// uncounted trace carries no trace of the counting.

#include <cstdint>

namespace kdtrace {

struct TraceCounts {
  std::uint64_t intersection_tests = 0;   // ray/triangle tests performed
  std::uint64_t intersections_found = 0;  // tests that reported a hit
  std::uint64_t traversal_steps = 0;      // inner nodes visited, box blocks tested, ropes followed
  std::uint64_t leaves_visited = 0;       // leaves visited
  // Of the steps: the blocks of eight boxes tested in leaf clusters and
  // cluster groups (each block a step), the rest being the tree's inner
  // nodes and the ropes' moves from cell to cell.
  std::uint64_t cluster_box_blocks = 0;

  TraceCounts& operator+=(const TraceCounts& o) {
    intersection_tests += o.intersection_tests;
    intersections_found += o.intersections_found;
    traversal_steps += o.traversal_steps;
    leaves_visited += o.leaves_visited;
    cluster_box_blocks += o.cluster_box_blocks;
    return *this;
  }

  TraceCounts& operator-=(const TraceCounts& o) {
    intersection_tests -= o.intersection_tests;
    intersections_found -= o.intersections_found;
    traversal_steps -= o.traversal_steps;
    leaves_visited -= o.leaves_visited;
    cluster_box_blocks -= o.cluster_box_blocks;
    return *this;
  }
};

template <bool Enabled>
struct Counter {
  TraceCounts counts;
  void test() { ++counts.intersection_tests; }
  void tests(unsigned n) { counts.intersection_tests += n; }
  void found() { ++counts.intersections_found; }
  void step() { ++counts.traversal_steps; }
  void leaf() { ++counts.leaves_visited; }
  // A step that tests a cluster's block of leaf boxes.
  void boxBlock() {
    step();
    ++counts.cluster_box_blocks;
  }
};

template <>
struct Counter<false> {
  TraceCounts counts;  // stays zero
  void test() {}
  void tests(unsigned) {}
  void found() {}
  void step() {}
  void leaf() {}
  void boxBlock() {}
};

}  // namespace kdtrace
