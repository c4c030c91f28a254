#pragma once
// What both k-d tree builders share: the references they sort into nodes,
// the bounds a straddling triangle has in a child, the writer that lays the
// nodes out, and the limits that keep degenerate input from running away.

#include "accel/kd/kd_tree.h"
#include "accel/triangle_soup.h"
#include "geometry/triangle_clipping.h"

#include <algorithm>
#include <thread>
#include <vector>

namespace kdtrace {

// A triangle as a node holds it: its index and its bounds within the
// node's cell (the whole triangle's box unless it was split off).
struct KdReference {
  std::uint32_t triangle;
  Bounds3 bounds;
};

// The references of all triangles that can be hit (those with a NaN or
// infinite coordinate cannot, and stay out of the tree), and their box.
std::vector<KdReference> initialReferences(const TriangleSoup& soup, Bounds3& scene_box);

// The bounds of a straddling triangle in the two children of a cell split
// at position on axis: those of its clipped parts (StraddlePolicy::clip)
// or its box cut to each child (StraddlePolicy::both). reference: its
// bounds within the cell. Empty for a child a clipped triangle misses.
PartBounds boundsInChildren(const TriangleSoup& soup, std::uint32_t triangle, const Bounds3& reference, int axis,
                            float position, StraddlePolicy policy);

// The depth limit for N triangles: the options' or 8 + 1.3 log2(N / w) (w
// the leaf blocks' width, 1 without blocks) plus the options' extra depth.
unsigned depthLimit(const KdTreeOptions& options, std::size_t triangles);

// The references a subtree may hold: a guard against input whose triangles
// all overlap, which would otherwise be copied into both children level
// after level. The whole tree may hold 16 per triangle (at least a
// million); a node splits only if its children's references fit its share,
// and they divide the share in proportion to their references. So the
// leaves never hold more than the whole, and each node decides from its own
// figures alone: the tree is the same whichever thread builds which part.
class ReferenceShare {
public:
  static ReferenceShare whole(std::size_t triangles) {
    return ReferenceShare(std::max(16.0 * static_cast<double>(triangles), double(1u << 20)));
  }
  bool fits(std::size_t child_references) const { return static_cast<double>(child_references) <= references_; }
  // A child's share, for side_references of the children's total.
  ReferenceShare part(std::size_t side_references, std::size_t child_references) const {
    if (child_references == 0) return *this;
    return ReferenceShare(references_ * static_cast<double>(side_references) / static_cast<double>(child_references));
  }

private:
  explicit ReferenceShare(double references) : references_(references) {}
  double references_;
};

// Writes nodes in depth-first order and keeps the build's figures.
class KdTreeWriter {
public:
  explicit KdTreeWriter(const KdTreeOptions& options);

  // Appends a node; its triangles and kind are set later. Its box is kept
  // where the traversal tests node boxes (recursive, or tight bounds),
  // else only the root's, the scene's box.
  std::uint32_t addNode(const Bounds3& box);
  // Gives an inner node its own list, the straddlers of straddle=node.
  void setInnerTriangles(std::uint32_t node, const std::vector<std::uint32_t>& triangles);
  void makeLeaf(std::uint32_t node, const std::vector<std::uint32_t>& triangles, unsigned depth);
  void makeInner(std::uint32_t node, int axis, float split, std::uint32_t above_child);

  std::uint32_t nodeCount() const { return static_cast<std::uint32_t>(tree_.nodes.size()); }
  // Appends a subtree that another writer wrote (on another thread), as if
  // written here: its nodes follow, their child and triangle indices
  // shifted. Returns the index of its root.
  std::uint32_t appendSubtree(KdTree&& subtree);

  // The nodes written so far (and their boxes as addNode keeps them): a
  // subtree for appendSubtree.
  KdTree subtree() { return std::move(tree_); }

  KdTree finish();

private:
  // Appends a run, beginning a block (alignToBlock).
  TriangleRun appendTriangles(const std::vector<std::uint32_t>& triangles);
  // With leaf blocks: pads the references so that the next run begins a
  // block.
  void alignToBlock();

  KdTree tree_;
  bool keeps_boxes_;
};

// work(s) for each share s of [0, shares), each on a thread of its own
// (share 0 on the caller's).
template <typename Work>
void forEachShare(std::size_t shares, Work work) {
  std::vector<std::thread> helpers;
  for (std::size_t s = 1; s < shares; ++s) helpers.emplace_back(work, s);
  work(0);
  for (std::thread& helper : helpers) helper.join();
}

// The leaves' triangles as blocks of the options' width
// (KdTreeOptions::leaf_block_width, none for 0), block k holding
// triangle_indices[wk, wk + w) where a run covers them.
void addLeafBlocks(KdTree& tree, const TriangleSoup& soup);

// The tree's upper part for single rays (KdTree::cluster_nodes), each
// subtree with at most options.leaf_cluster_size leaves that hold
// triangles (below a larger subtree) a leaf cluster.
void addLeafClusters(KdTree& tree, const TriangleSoup& soup);

// The upper part's ropes (KdTree::cluster_ropes) where the options ask for
// them (KdTreeOptions::cluster_ropes).
void addClusterRopes(KdTree& tree);

// The references' triangles, as the writer takes them.
std::vector<std::uint32_t> trianglesOf(const std::vector<KdReference>& references);

// The box of the references, within the cell.
Bounds3 tightBox(const std::vector<KdReference>& references, const Bounds3& cell);

}  // namespace kdtrace
