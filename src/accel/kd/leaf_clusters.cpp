// Leaf clusters (leaf_cluster.h) made from a built tree: the tree's upper
// part written again in depth-first order for single rays, each subtree
// with at most leaf_cluster_size leaves holding triangles (below a larger
// one) written as one node naming its leaves' boxes. The tree's own nodes
// stay as they were, for packets (whose rays the boxes would part) and
// everything else.

#include "accel/kd/kd_build_support.h"
#include "geometry/corner_registers.h"

#include <algorithm>

namespace kdtrace {
namespace {

// Each build thread fills the boxes of at least this many leaves: fewer
// are quicker filled than a thread is started.
constexpr std::size_t kBoxesPerThread = 4096;

class LeafClusterWriter {
public:
  LeafClusterWriter(const KdTree& tree, const TriangleSoup& soup)
      : tree_(tree), soup_(soup), limit_(tree.options.leaf_cluster_size), leaves_(tree.nodes.size()) {
    countLeaves(0);
  }

  // Writes node's subtree, whose cell is given, from nodes.size() on.
  void write(std::uint32_t node, const Bounds3& cell) {
    const KdNode source = tree_.nodes[node];
    const std::size_t index = nodes.size();
    nodes.push_back(source);
    if (source.isLeaf()) return;
    if (leaves_[node] > 0 && leaves_[node] <= limit_) {
      nodes[index].makeCluster(addCluster(node, cell));
      return;
    }
    const auto [below, above] = cell.halves(source.axis(), source.split);
    write(node + 1, below);
    const auto above_index = static_cast<std::uint32_t>(nodes.size());
    write(source.aboveChild(), above);
    nodes[index].makeInner(source.axis(), source.split, above_index);
  }

  // The lanes' boxes, left for the build's threads: the triangles' bounds
  // within each leaf's cell.
  void fillBoxes() {
    const std::size_t shares = std::min<std::size_t>(tree_.options.buildThreadCount(), 1 + pending_.size() / kBoxesPerThread);
    forEachShare(shares, [&](std::size_t s) {
      for (std::size_t i = pending_.size() * s / shares; i < pending_.size() * (s + 1) / shares; ++i) {
        const PendingBox& p = pending_[i];
        const Bounds3 box = Bounds3::intersection(leafBounds(p.run), p.cell);
        LeafBoxBlock& block = blocks[p.lane / LeafBoxBlock::kWidth];
        const std::uint32_t lane = p.lane % LeafBoxBlock::kWidth;
        for (int axis = 0; axis < 3; ++axis) block.lo[axis][lane] = box.lo[axis], block.hi[axis][lane] = box.hi[axis];
      }
    });
  }

  std::vector<KdNode> nodes;
  std::vector<LeafBoxBlock> blocks;

private:
  // A lane (counted over all blocks) whose box is still to be filled.
  struct PendingBox {
    std::uint32_t lane;
    TriangleRun run;
    Bounds3 cell;
  };

  // The bounds of a leaf's triangles, in SSE registers, the corners of
  // one a few ahead fetched while one is taken (a leaf's triangles lie
  // anywhere in the soup).
  Bounds3 leafBounds(TriangleRun run) const {
    constexpr std::uint32_t kAhead = 4;
    const std::uint32_t* triangles = tree_.triangle_indices.data() + run.first;
    __m128 lo, hi;
    emptyBounds(lo, hi);
    for (std::uint32_t k = 0; k < run.count; ++k) {
      if (k + kAhead < run.count) __builtin_prefetch(&soup_.corners[triangles[k + kAhead]]);
      __m128 triangle_lo, triangle_hi;
      cornerBounds(loadCorners(soup_.corners[triangles[k]]), triangle_lo, triangle_hi);
      extendBy(lo, hi, triangle_lo, triangle_hi);
    }
    return toBounds(lo, hi);
  }

  std::uint32_t countLeaves(std::uint32_t node) {
    const KdNode& n = tree_.nodes[node];
    if (n.isLeaf()) return leaves_[node] = n.isEmptyLeaf() ? 0 : 1;
    return leaves_[node] = countLeaves(node + 1) + countLeaves(n.aboveChild());
  }

  LeafClusterRun addCluster(std::uint32_t node, const Bounds3& cell) {
    const LeafClusterRun run{static_cast<std::uint32_t>(blocks.size()), leaves_[node]};
    blocks.resize(blocks.size() + (run.leaves + LeafBoxBlock::kWidth - 1) / LeafBoxBlock::kWidth);
    std::uint32_t lane = run.first_block * LeafBoxBlock::kWidth;
    addLeaves(node, cell, lane);
    return run;
  }

  // The subtree's leaves with triangles, in depth-first order, from lane
  // on (counted over all blocks).
  void addLeaves(std::uint32_t node, const Bounds3& cell, std::uint32_t& lane) {
    const KdNode& n = tree_.nodes[node];
    if (n.isLeaf()) {
      if (n.isEmptyLeaf()) return;
      const TriangleRun run = n.leafTriangles();
      blocks[lane / LeafBoxBlock::kWidth].runs[lane % LeafBoxBlock::kWidth] = run;
      pending_.push_back({lane++, run, cell});
      return;
    }
    const auto [below, above] = cell.halves(n.axis(), n.split);
    addLeaves(node + 1, below, lane);
    addLeaves(n.aboveChild(), above, lane);
  }

  const KdTree& tree_;
  const TriangleSoup& soup_;
  const std::uint32_t limit_;
  std::vector<std::uint32_t> leaves_;  // each node's leaves with triangles
  std::vector<PendingBox> pending_;
};

}  // namespace

void addLeafClusters(KdTree& tree, const TriangleSoup& soup) {
  if (tree.options.leaf_cluster_size == 0 || tree.nodes.empty()) return;
  LeafClusterWriter writer(tree, soup);
  writer.write(0, tree.boxes[0]);
  writer.fillBoxes();
  tree.cluster_nodes = std::move(writer.nodes);
  tree.leaf_clusters = static_cast<std::size_t>(
      std::count_if(tree.cluster_nodes.begin(), tree.cluster_nodes.end(), [](const KdNode& n) { return n.isCluster(); }));
  tree.cluster_blocks = std::move(writer.blocks);
}

}  // namespace kdtrace
