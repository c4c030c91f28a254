#pragma once
// A k-d tree over a triangle soup, stored flat: nodes in depth-first order,
// each inner node's below child right after it, the above child wherever
// its subtree starts.

#include "accel/kd/kd_options.h"
#include "geometry/bounds3.h"

#include <cstdint>
#include <vector>

namespace kdtrace {

struct KdNode {
  static constexpr std::uint32_t kLeafAxis = 3;

  float split = 0;                // inner nodes: the plane's position on axis()
  std::uint32_t axis_and_above = kLeafAxis;  // bits 0-1: axis (3: leaf); 2-31: above child
  std::uint32_t first = 0;        // the node's triangles: triangle_indices[first, first + count)
  std::uint32_t count = 0;

  bool isLeaf() const { return (axis_and_above & 3u) == kLeafAxis; }
  int axis() const { return static_cast<int>(axis_and_above & 3u); }
  std::uint32_t aboveChild() const { return axis_and_above >> 2; }

  void makeInner(int axis, float position, std::uint32_t above_child) {
    split = position;
    axis_and_above = (above_child << 2) | static_cast<std::uint32_t>(axis);
  }
};

struct KdTree {
  KdTreeOptions options;
  std::vector<KdNode> nodes;
  std::vector<Bounds3> boxes;  // per node: its cell, or its tight box
  std::vector<std::uint32_t> triangle_indices;

  // Figures of the build.
  unsigned max_depth = 0;
  std::size_t leaves = 0;
  double build_seconds = 0;

  std::size_t bytes() const {
    return nodes.size() * sizeof(KdNode) + boxes.size() * sizeof(Bounds3) +
           triangle_indices.size() * sizeof(std::uint32_t);
  }
};

}  // namespace kdtrace
