#pragma once
// Ropes (Havran, "Heuristic Ray Shooting Algorithms", 2000) on the single
// rays' upper tree (KdTreeOptions::cluster_ropes): each node of
// KdTree::cluster_nodes knows its cell and, for each of the cell's six
// faces, the smallest node on the other side whose cell holds the whole
// face. A ray starting inside the scene, such as a shadow ray from a hit,
// then starts in the cluster (or leaf) that holds its origin, the one where
// its thread's last nearest hit was found as a rule, and moves on from cell to
// neighbouring cell, searching each with the stack, instead of descending
// from the root to its origin first and climbing back through the stack.
// Ropes on every node of the whole tree had cost more than they saved: the
// records (52 MB on the 1.6 M teapot) outgrew the caches. The upper tree's
// fit them (10,431 nodes, 500 KB).

#include "geometry/bounds3.h"

#include <cstdint>

namespace kdtrace {

struct NodeRopes {
  static constexpr std::uint32_t kNone = ~0u;  // a face on the scene's box

  Bounds3 cell;
  // The node beyond each face: [axis][0] beyond the low face, [axis][1]
  // beyond the high one.
  std::uint32_t beyond[3][2];
};
static_assert(sizeof(NodeRopes) == 48, "a cell and six ropes");

}  // namespace kdtrace
