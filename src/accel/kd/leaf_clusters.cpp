// Leaf clusters (leaf_cluster.h) made from a built tree: each subtree with
// at most leaf_cluster_size leaves holding triangles, below a larger one,
// gets a node naming its leaves' boxes, written in front of the subtree
// (the tree is written out again in depth-first order). Single rays search
// the cluster by its boxes; packets, whose rays the boxes would part, walk
// the subtree that follows it.

#include "accel/kd/kd_build_support.h"

namespace kdtrace {
namespace {

class LeafClusterWriter {
public:
  LeafClusterWriter(const KdTree& tree, const TriangleSoup& soup)
      : tree_(tree), soup_(soup), limit_(tree.options.leaf_cluster_size), leaves_(tree.nodes.size()) {
    countLeaves(0);
  }

  // Writes node's subtree, whose cell is given, from nodes.size() on; a
  // cluster (where `clustering` and the subtree is small enough) is
  // followed by its subtree as it was, which packets walk.
  void write(std::uint32_t node, const Bounds3& cell, bool clustering = true) {
    const KdNode source = tree_.nodes[node];
    if (clustering && !source.isLeaf() && leaves_[node] > 0 && leaves_[node] <= limit_) {
      nodes.emplace_back().makeCluster(addCluster(node, cell));
      clustering = false;
    }
    const std::size_t index = nodes.size();
    nodes.push_back(source);
    if (source.isLeaf()) return;
    Bounds3 below = cell, above = cell;
    below.hi[source.axis()] = above.lo[source.axis()] = source.split;
    write(node + 1, below, clustering);
    const auto above_index = static_cast<std::uint32_t>(nodes.size());
    write(source.aboveChild(), above, clustering);
    nodes[index].makeInner(source.axis(), source.split, above_index);
  }

  std::vector<KdNode> nodes;
  std::vector<LeafBoxBlock> blocks;

private:
  std::uint32_t countLeaves(std::uint32_t node) {
    const KdNode& n = tree_.nodes[node];
    if (n.isLeaf()) return leaves_[node] = n.isEmptyLeaf() ? 0 : 1;
    return leaves_[node] = countLeaves(node + 1) + countLeaves(n.aboveChild());
  }

  LeafClusterRun addCluster(std::uint32_t node, const Bounds3& cell) {
    const LeafClusterRun run{static_cast<std::uint32_t>(blocks.size()), leaves_[node]};
    blocks.resize(blocks.size() + (run.leaves + LeafBoxBlock::kWidth - 1) / LeafBoxBlock::kWidth);
    for (std::size_t b = run.first_block; b < blocks.size(); ++b) emptyBlock(blocks[b]);
    std::uint32_t lane = 0;
    addLeaves(node, cell, run.first_block, lane);
    return run;
  }

  static void emptyBlock(LeafBoxBlock& block) {
    for (int axis = 0; axis < 3; ++axis)
      for (int lane = 0; lane < LeafBoxBlock::kWidth; ++lane) block.lo[axis][lane] = 1, block.hi[axis][lane] = 0;
  }

  // The subtree's leaves with triangles, from lane on (counting from the
  // cluster's first block), in depth-first order.
  void addLeaves(std::uint32_t node, const Bounds3& cell, std::uint32_t first_block, std::uint32_t& lane) {
    const KdNode& n = tree_.nodes[node];
    if (n.isLeaf()) {
      if (n.isEmptyLeaf()) return;
      const TriangleRun run = n.leafTriangles();
      Bounds3 bounds;
      for (std::uint32_t i = run.first; i < run.first + run.count; ++i)
        bounds.extend(soup_.bounds(tree_.triangle_indices[i]));
      const Bounds3 box = Bounds3::intersection(bounds, cell);
      LeafBoxBlock& block = blocks[first_block + lane / LeafBoxBlock::kWidth];
      const std::uint32_t k = lane++ % LeafBoxBlock::kWidth;
      for (int axis = 0; axis < 3; ++axis) block.lo[axis][k] = box.lo[axis], block.hi[axis][k] = box.hi[axis];
      block.runs[k] = run;
      return;
    }
    Bounds3 below = cell, above = cell;
    below.hi[n.axis()] = above.lo[n.axis()] = n.split;
    addLeaves(node + 1, below, first_block, lane);
    addLeaves(n.aboveChild(), above, first_block, lane);
  }

  const KdTree& tree_;
  const TriangleSoup& soup_;
  const std::uint32_t limit_;
  std::vector<std::uint32_t> leaves_;  // each node's leaves with triangles
};

}  // namespace

void addLeafClusters(KdTree& tree, const TriangleSoup& soup) {
  if (tree.options.leaf_cluster_size == 0 || tree.nodes.empty()) return;
  LeafClusterWriter writer(tree, soup);
  writer.write(0, tree.boxes[0]);
  tree.nodes = std::move(writer.nodes);
  tree.cluster_blocks = std::move(writer.blocks);
}

}  // namespace kdtrace
