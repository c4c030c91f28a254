// Leaf clusters (leaf_cluster.h) made from a built tree: the tree's upper
// part written again in depth-first order for single rays, each subtree
// with at most leaf_cluster_size leaves holding triangles (below a larger
// one) written as one node naming its leaves' boxes; with cluster groups,
// each subtree above them holding two to cluster_group_size clusters
// (below a larger one) as one node naming their boxes, a leaf of the upper
// tree that holds triangles counting as a cluster of one leaf there; and
// with groups the upper tree once more without them, naming the same
// clusters, for nearest-hit packets. The tree's own nodes stay as they
// were, for packets walking whole subtrees (whose rays the boxes would
// part) and everything else.

#include "accel/kd/kd_build_support.h"
#include "geometry/corner_registers.h"

#include <algorithm>
#include <limits>

namespace kdtrace {
namespace {

// Each build thread fills the boxes of at least this many leaves: fewer
// are quicker filled than a thread is started.
constexpr std::size_t kBoxesPerThread = 4096;

class LeafClusterWriter {
public:
  LeafClusterWriter(const KdTree& tree, const TriangleSoup& soup)
      : tree_(tree), soup_(soup), limit_(tree.options.leaf_cluster_size),
        leaves_(tree.nodes.size()), clusters_(tree.nodes.size()), made_(tree.nodes.size()) {
    countLeaves(0);
    countClusters(0);
  }

  // Writes node's subtree, whose cell is given, to the end of out, with
  // cluster groups of two to group_limit clusters (0: none). A cluster
  // written before is named again, not made anew.
  void write(std::uint32_t node, const Bounds3& cell, std::uint32_t group_limit, std::vector<KdNode>& out) {
    const KdNode source = tree_.nodes[node];
    const std::size_t index = out.size();
    out.push_back(source);
    if (source.isLeaf()) return;
    if (formsCluster(node)) {
      out[index].makeCluster(clusterOf(node, cell));
      return;
    }
    if (clusters_[node] >= 2 && clusters_[node] <= group_limit) {
      out[index].makeClusterGroup(addGroup(node, cell));
      return;
    }
    const auto [below, above] = cell.halves(source.axis(), source.split);
    write(node + 1, below, group_limit, out);
    const auto above_index = static_cast<std::uint32_t>(out.size());
    write(source.aboveChild(), above, group_limit, out);
    out[index].makeInner(source.axis(), source.split, above_index);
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

  // Each group's clusters' boxes: the bounds of their leaves' boxes (once
  // fillBoxes has filled those).
  void fillGroupBoxes() {
    constexpr std::uint32_t kGroupWidth = ClusterBoxBlock::kWidth, kLeafWidth = LeafBoxBlock::kWidth;
    for (const std::uint32_t lane : pending_clusters_) {
      ClusterBoxBlock& group = groups[lane / kGroupWidth];
      const LeafClusterRun run = group.runs[lane % kGroupWidth];
      const std::uint32_t first = run.first_block * kLeafWidth;
      for (int axis = 0; axis < 3; ++axis) {
        float lo = std::numeric_limits<float>::infinity(), hi = -lo;
        for (std::uint32_t leaf = first; leaf < first + run.leaves; ++leaf) {
          lo = std::min(lo, blocks[leaf / kLeafWidth].lo[axis][leaf % kLeafWidth]);
          hi = std::max(hi, blocks[leaf / kLeafWidth].hi[axis][leaf % kLeafWidth]);
        }
        group.lo[axis][lane % kGroupWidth] = lo;
        group.hi[axis][lane % kGroupWidth] = hi;
      }
    }
  }

  std::size_t clusterCount() const { return cluster_count_; }

  std::vector<KdNode> nodes, nearest_packet_nodes;
  std::vector<LeafBoxBlock> blocks;
  std::vector<ClusterBoxBlock> groups;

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

  // An inner node whose subtree becomes a cluster.
  bool formsCluster(std::uint32_t node) const {
    return !tree_.nodes[node].isLeaf() && leaves_[node] > 0 && leaves_[node] <= limit_;
  }

  // A node that stands for one cluster in a group (with triangles below
  // it): an inner node forming a cluster, or a leaf of the upper tree.
  bool isClusterRoot(std::uint32_t node) const { return tree_.nodes[node].isLeaf() || formsCluster(node); }

  // The clusters a group of the node's subtree would hold: its subtrees
  // that form clusters and its upper leaves with triangles.
  std::uint32_t countClusters(std::uint32_t node) {
    if (isClusterRoot(node)) return clusters_[node] = leaves_[node] > 0 ? 1 : 0;
    return clusters_[node] = countClusters(node + 1) + countClusters(tree_.nodes[node].aboveChild());
  }

  // Room for this many more boxes, in whole blocks at the end of blocks;
  // the first new block's index.
  template <typename Block>
  static std::uint32_t appendBlocks(std::vector<Block>& blocks, std::uint32_t boxes) {
    const auto first = static_cast<std::uint32_t>(blocks.size());
    blocks.resize(blocks.size() + (boxes + Block::kWidth - 1) / Block::kWidth);
    return first;
  }

  // The group's lanes: the subtree's clusters, in depth-first order.
  ClusterGroupRun addGroup(std::uint32_t node, const Bounds3& cell) {
    const ClusterGroupRun run{appendBlocks(groups, clusters_[node]), clusters_[node]};
    std::uint32_t lane = run.first_block * ClusterBoxBlock::kWidth;
    const auto is_cluster_root = [&](std::uint32_t n) { return isClusterRoot(n); };
    forEachTop(node, cell, is_cluster_root, [&](std::uint32_t n, const Bounds3& n_cell) {
      if (leaves_[n] == 0) return;
      groups[lane / ClusterBoxBlock::kWidth].runs[lane % ClusterBoxBlock::kWidth] = clusterOf(n, n_cell);
      pending_clusters_.push_back(lane++);
    });
    return run;
  }

  // The cluster of the node's subtree, made on first call.
  LeafClusterRun clusterOf(std::uint32_t node, const Bounds3& cell) {
    if (made_[node].leaves == 0) made_[node] = addCluster(node, cell);
    return made_[node];
  }

  // The cluster's lanes: the subtree's leaves with triangles, in
  // depth-first order.
  LeafClusterRun addCluster(std::uint32_t node, const Bounds3& cell) {
    ++cluster_count_;
    const LeafClusterRun run{appendBlocks(blocks, leaves_[node]), leaves_[node]};
    std::uint32_t lane = run.first_block * LeafBoxBlock::kWidth;
    const auto is_leaf = [&](std::uint32_t n) { return tree_.nodes[n].isLeaf(); };
    forEachTop(node, cell, is_leaf, [&](std::uint32_t n, const Bounds3& n_cell) {
      if (tree_.nodes[n].isEmptyLeaf()) return;
      const TriangleRun leaf = tree_.nodes[n].leafTriangles();
      blocks[lane / LeafBoxBlock::kWidth].runs[lane % LeafBoxBlock::kWidth] = leaf;
      pending_.push_back({lane++, leaf, n_cell});
    });
    return run;
  }

  // The subtree's topmost nodes for which is_top holds (a leaf must), in
  // depth-first order, each given to take with its cell.
  template <typename IsTop, typename Take>
  void forEachTop(std::uint32_t node, const Bounds3& cell, const IsTop& is_top, const Take& take) const {
    if (is_top(node)) return take(node, cell);
    const KdNode& n = tree_.nodes[node];
    const auto [below, above] = cell.halves(n.axis(), n.split);
    forEachTop(node + 1, below, is_top, take);
    forEachTop(n.aboveChild(), above, is_top, take);
  }

  const KdTree& tree_;
  const TriangleSoup& soup_;
  const std::uint32_t limit_;
  std::vector<std::uint32_t> leaves_;    // each node's leaves with triangles
  std::vector<std::uint32_t> clusters_;  // each node's clusters, as countClusters counts them
  std::vector<LeafClusterRun> made_;     // each node's cluster, once made (none: no leaves)
  std::vector<PendingBox> pending_;
  std::vector<std::uint32_t> pending_clusters_;  // the groups' lanes whose boxes are still to be filled
  std::size_t cluster_count_ = 0;
};

}  // namespace

void addLeafClusters(KdTree& tree, const TriangleSoup& soup) {
  if (tree.options.leaf_cluster_size == 0 || tree.nodes.empty()) return;
  LeafClusterWriter writer(tree, soup);
  writer.write(0, tree.boxes[0], tree.options.cluster_group_size, writer.nodes);
  if (tree.options.cluster_group_size > 0) writer.write(0, tree.boxes[0], 0, writer.nearest_packet_nodes);
  writer.fillBoxes();
  writer.fillGroupBoxes();
  tree.cluster_nodes = std::move(writer.nodes);
  tree.nearest_packet_nodes = std::move(writer.nearest_packet_nodes);
  tree.leaf_clusters = writer.clusterCount();
  tree.cluster_blocks = std::move(writer.blocks);
  tree.cluster_groups = std::move(writer.groups);
}

}  // namespace kdtrace
