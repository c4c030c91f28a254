#pragma once
// Leaf clusters (KdTreeOptions::leaf_cluster_size): the leaves of a small
// subtree, kept as their boxes, eight to a block, in place of the
// subtree's splits. A ray tests eight boxes with one SIMD slab test and
// then visits the leaves it meets nearest first, instead of stepping down
// through the subtree's planes and the empty space they cut off (deep in
// the tree neighbouring rays part, and each step is a branch they do not
// repeat). A leaf's box is its triangles' bounds within its cell: it holds
// every point where a ray meets one of them there, so a ray that misses
// the box cannot hit the leaf's triangles within the cell, and a hit
// outside the cell is found in the leaf that holds it.
//
// Cluster groups (KdTreeOptions::cluster_group_size) do the same one level
// up: the clusters of a small subtree above them, kept as their boxes (each
// the bounds of its leaves' boxes) in blocks, in place of the splits
// between them. A ray that passes near the surface without meeting it
// tests one block there instead of stepping through the empty cells the
// upper tree's splits cut off around the clusters.

#include "accel/kd/triangle_run.h"
#include "geometry/simd_lanes.h"

#include <cstdint>
#include <limits>

namespace kdtrace {

// Wider than the cells' kSlabSlack: a box's entry and exit come from
// products with the inverse direction, and a box as thin as a flat leaf's
// has them equal.
constexpr float kClusterSlack = 1 + 32 * std::numeric_limits<float>::epsilon();

// A ray as the boxes' slab test reads it: origin and inverse direction in
// every lane, and by axis whether the direction's sign bit is set (the
// ray then meets a box's high side first).
struct ClusterRay {
  Lanes8 origin[3], inverse[3];
  bool negative[3];

  ClusterRay(const float (&o)[3], const float (&inverse_direction)[3], const bool (&sign_bit)[3]) {
    for (int axis = 0; axis < 3; ++axis) {
      origin[axis] = Lanes8::broadcast(o[axis]);
      inverse[axis] = Lanes8::broadcast(inverse_direction[axis]);
      negative[axis] = sign_bit[axis];
    }
  }
};

// A leaf cluster's boxes: KdTree::cluster_blocks[first_block, ...), the
// first `leaves` lanes of them.
struct LeafClusterRun {
  std::uint32_t first_block = 0;
  std::uint32_t leaves = 0;
};

// A cluster group's clusters' boxes: KdTree::cluster_groups[first_block,
// ...), the first `clusters` lanes of them.
struct ClusterGroupRun {
  std::uint32_t first_block = 0;
  std::uint32_t clusters = 0;
};

// Eight boxes, component by component, with what each bounds: a leaf's
// triangles (LeafBoxBlock) or a leaf cluster (ClusterBoxBlock, a cluster
// group's). Lanes past the last box are zero; the count of boxes masks them
// off.
template <typename Run>
struct alignas(32) BoxBlock {
  static constexpr int kWidth = 8;
  float lo[3][kWidth], hi[3][kWidth];  // [axis][box]
  Run runs[kWidth];

  // The boxes (a bit each) the ray meets within [0, t_max], and the
  // parameter where it enters each. Each axis's near side is the one the
  // direction's sign says. A zero direction component makes the sides'
  // parameters infinite, or NaN for a ray in a side's plane: max and min
  // return their second operand for NaN, so that such a side then leaves
  // the interval as it was (the ray runs along the box's face).
  int intersect(const ClusterRay& ray, Lanes8 t_max, Lanes8& t_enter) const {
    Lanes8 t_exit = t_max;
    t_enter = Lanes8::zero();
    for (int axis = 0; axis < 3; ++axis) {
      const float* near = ray.negative[axis] ? hi[axis] : lo[axis];
      const float* far = ray.negative[axis] ? lo[axis] : hi[axis];
      const Lanes8 t_near = (Lanes8::load(near) - ray.origin[axis]) * ray.inverse[axis];
      const Lanes8 t_far = (Lanes8::load(far) - ray.origin[axis]) * ray.inverse[axis];
      t_enter = max(t_near, t_enter);
      t_exit = min(t_far * Lanes8::broadcast(kClusterSlack), t_exit);
    }
    return lessEqual(t_enter, t_exit).mask();
  }
};
using LeafBoxBlock = BoxBlock<TriangleRun>;
using ClusterBoxBlock = BoxBlock<LeafClusterRun>;
static_assert(sizeof(LeafBoxBlock) == 256 && sizeof(ClusterBoxBlock) == 256, "a block is four cache lines");

// Of the boxes in met (a bit each), the one the ray enters first (the
// lowest of equals).
inline std::uint32_t firstEntered(std::uint32_t met, const float* t_enter) {
  std::uint32_t first = static_cast<std::uint32_t>(__builtin_ctz(met));
  for (std::uint32_t rest = met & (met - 1); rest != 0; rest &= rest - 1) {
    const auto k = static_cast<std::uint32_t>(__builtin_ctz(rest));
    if (t_enter[k] < t_enter[first]) first = k;
  }
  return first;
}

}  // namespace kdtrace
