#pragma once
// A k-d tree over a triangle soup, stored flat: eight-byte nodes in
// depth-first order, each inner node's below child right after it, the
// above child wherever its subtree starts; leaves as runs of triangle
// indices.

#include "accel/default_init_allocator.h"
#include "accel/kd/cluster_ropes.h"
#include "accel/kd/kd_options.h"
#include "accel/kd/leaf_cluster.h"
#include "accel/kd/triangle_run.h"
#include "geometry/bounds3.h"
#include "geometry/diagonal_slabs.h"
#include "geometry/triangle_block.h"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace kdtrace {

// Eight bytes: the split (inner nodes) or the first reference (leaves), and
// the axis (3: leaf) with the above child (inner) or the count (leaves).
// A leaf cluster (in a tree's cluster_nodes) is a leaf whose count has
// kClusterFlag set: its first block and its number of leaves; a cluster
// group one whose count has kGroupFlag set: its first block of the
// clusters' boxes and its number of clusters.
struct KdNode {
  static constexpr std::uint32_t kLeafTag = 3;
  static constexpr std::uint32_t kClusterFlag = 1u << 29;
  static constexpr std::uint32_t kGroupFlag = 1u << 28;

  union {
    float split;
    std::uint32_t first;
  };
  std::uint32_t bits = kLeafTag;

  KdNode() : first(0) {}

  bool isLeaf() const { return (bits & 3u) == kLeafTag; }
  // A leaf without triangles: the SAH makes them to cut off empty space.
  bool isEmptyLeaf() const { return bits == kLeafTag; }
  int axis() const { return static_cast<int>(bits & 3u); }
  std::uint32_t aboveChild() const { return bits >> 2; }
  TriangleRun leafTriangles() const { return {first, bits >> 2}; }
  bool isCluster() const { return isLeaf() && ((bits >> 2) & kClusterFlag) != 0; }
  LeafClusterRun cluster() const { return {first, (bits >> 2) & ~kClusterFlag}; }
  // A leaf cluster or a cluster group: the single rays' nodes' leaves
  // searched by boxes.
  bool holdsClusters() const { return isLeaf() && ((bits >> 2) & (kClusterFlag | kGroupFlag)) != 0; }
  bool isClusterGroup() const { return isLeaf() && ((bits >> 2) & kGroupFlag) != 0; }
  ClusterGroupRun clusterGroup() const { return {first, (bits >> 2) & ~kGroupFlag}; }

  void makeLeaf(TriangleRun run) {
    first = run.first;
    bits = (run.count << 2) | kLeafTag;
  }
  void makeCluster(LeafClusterRun run) {
    first = run.first_block;
    bits = ((run.leaves | kClusterFlag) << 2) | kLeafTag;
  }
  void makeClusterGroup(ClusterGroupRun run) {
    first = run.first_block;
    bits = ((run.clusters | kGroupFlag) << 2) | kLeafTag;
  }
  void makeInner(int axis, float position, std::uint32_t above_child) {
    split = position;
    bits = (above_child << 2) | static_cast<std::uint32_t>(axis);
  }
};
static_assert(sizeof(KdNode) == 8, "nodes are eight bytes");

// A tree's leaf blocks, left unwritten as the vector grows (the threads
// filling them write each once).
template <typename Block>
using LeafBlocks = std::vector<Block, DefaultInitAllocator<Block>>;

struct KdTree {
  KdTreeOptions options;
  std::vector<KdNode> nodes;
  // straddle=node: each node's own list (inner nodes; empty otherwise).
  std::vector<TriangleRun> inner_lists;
  // Each node's box (its cell, or its tight box) where the traversal needs
  // them: recursive, or tight bounds. Otherwise the root's alone.
  std::vector<Bounds3> boxes;
  // With KdTreeOptions::diagonal_slabs: the face diagonals' slabs around
  // the triangles, measured from the root box's centre.
  DiagonalSlabs diagonal_slabs;
  // With leaf blocks of width w each run (a leaf's or an inner list's)
  // begins at a multiple of w, so that block first / w onwards holds a
  // leaf's triangles, and a subtree written on another thread and appended
  // lies as one thread would write it; the gaps between runs repeat a
  // triangle and belong to no run. An empty leaf's run is {0, 0}.
  std::vector<std::uint32_t> triangle_indices;
  LeafBlocks<TriangleBlock4> blocks4;  // the leaf blocks of width 4
  LeafBlocks<TriangleBlock8> blocks8;  // or 8
  // With leaf clusters (KdTreeOptions::leaf_cluster_size): the nodes as
  // single rays (and any-hit packets searching clusters) walk them, the
  // tree's upper part down to its clusters and cluster groups, and the
  // clusters' boxes, each cluster's in consecutive blocks.
  std::vector<KdNode> cluster_nodes;
  std::vector<LeafBoxBlock> cluster_blocks;
  // With cluster groups (KdTreeOptions::cluster_group_size): the groups'
  // boxes, each group's in consecutive blocks, and the upper tree as
  // nearest-hit packets walk it, down to the clusters without groups. (A
  // packet's rays search the clusters they reach one by one; stopping at
  // the groups, primary rays, which meet the surface together, would part
  // sooner: packets of four took 1.02 to 1.07 times the time. Any-hit
  // packets, whose rays start each in its own leaf, walk the single rays'
  // nodes, groups and all: 0.97 to 0.98 of their time.)
  std::vector<ClusterBoxBlock> cluster_groups;
  std::vector<KdNode> nearest_packet_nodes;
  // With ropes (KdTreeOptions::cluster_ropes): for each of cluster_nodes,
  // its cell and the nodes beyond its faces.
  std::vector<NodeRopes> cluster_ropes;

  // Figures of the build.
  unsigned max_depth = 0;
  std::size_t leaves = 0;
  std::size_t references = 0;  // triangles in leaves and inner lists, counted with repeats
  std::size_t leaf_clusters = 0;
  double build_seconds = 0;

  // The node's own triangles: a leaf's, or an inner node's straddlers.
  TriangleRun ownTriangles(std::uint32_t index) const {
    const KdNode& node = nodes[index];
    if (node.isLeaf()) return node.leafTriangles();
    return inner_lists.empty() ? TriangleRun{} : inner_lists[index];
  }

  // How many cluster groups the single rays' nodes have.
  std::size_t clusterGroupCount() const {
    return static_cast<std::size_t>(std::count_if(cluster_nodes.begin(), cluster_nodes.end(),
                                                  [](const KdNode& n) { return n.isClusterGroup(); }));
  }

  // The nodes nearest-hit packets walk to search the clusters ray by ray.
  const std::vector<KdNode>& nearestPacketNodes() const {
    return nearest_packet_nodes.empty() ? cluster_nodes : nearest_packet_nodes;
  }

  const LeafBlocks<TriangleBlock4>& leafBlocks(Lanes4) const { return blocks4; }
  const LeafBlocks<TriangleBlock8>& leafBlocks(Lanes8) const { return blocks8; }

  std::size_t bytes() const {
    return nodes.size() * sizeof(KdNode) + inner_lists.size() * sizeof(TriangleRun) +
           boxes.size() * sizeof(Bounds3) + triangle_indices.size() * sizeof(std::uint32_t) +
           blocks4.size() * sizeof(TriangleBlock4) + blocks8.size() * sizeof(TriangleBlock8) +
           cluster_nodes.size() * sizeof(KdNode) + cluster_blocks.size() * sizeof(LeafBoxBlock) +
           cluster_groups.size() * sizeof(ClusterBoxBlock) + nearest_packet_nodes.size() * sizeof(KdNode) +
           cluster_ropes.size() * sizeof(NodeRopes);
  }
};

}  // namespace kdtrace
