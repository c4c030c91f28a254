// The k-d tree builders: every triangle that can be hit is stored where rays
// will find it, and degenerate input keeps depth and memory bounded.

#include "accel/kd/kd_accelerator.h"
#include "accel/kd/kd_build_support.h"
#include "accel/kd/kd_builder.h"
#include "accel/kd/sah_split.h"
#include "engine/test_scenes.h"
#include "scene/teapot.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <random>

namespace kdtrace::testing {
namespace {

// The builders' variants: the traversal does not change a tree, so each
// is taken once, with the recursive traversal (the fast presets and the
// trees with leaf blocks exist only with the ordered one).
std::vector<KdTreeOptions> builderVariants() {
  std::vector<KdTreeOptions> variants;
  for (const KdTreeOptions& options : allKdVariants())
    if (options.traversal == Traversal::recursive || options.termination_factor != 1 || options.leaf_block_width > 0)
      variants.push_back(options);
  return variants;
}

// How often each triangle is stored, and checks of the layout on the way.
std::map<std::uint32_t, int> storedTriangles(const KdTree& tree) {
  std::map<std::uint32_t, int> stored;
  for (std::size_t n = 0; n < tree.nodes.size(); ++n) {
    const KdNode& node = tree.nodes[n];
    const TriangleRun run = tree.ownTriangles(static_cast<std::uint32_t>(n));
    for (std::uint32_t i = run.first; i < run.first + run.count; ++i) ++stored[tree.triangle_indices.at(i)];
    if (node.isLeaf()) continue;
    EXPECT_LT(n + 1, tree.nodes.size());
    EXPECT_LT(node.aboveChild(), tree.nodes.size());
    EXPECT_GT(node.aboveChild(), n + 1);
    // Children lie within their parent.
    if (tree.boxes.size() < tree.nodes.size()) continue;
    for (std::uint32_t child : {std::uint32_t(n + 1), node.aboveChild()}) {
      const Bounds3& b = tree.boxes[child];
      if (b.isEmpty()) continue;
      for (int axis = 0; axis < 3; ++axis) {
        EXPECT_GE(b.lo[axis], tree.boxes[n].lo[axis]);
        EXPECT_LE(b.hi[axis], tree.boxes[n].hi[axis]);
      }
    }
  }
  return stored;
}

TEST(KdStructure, EveryHittableTriangleIsStoredAndDegenerateInputStaysBounded) {
  for (const NamedScene& scene : differentialScenes()) {
    for (const KdTreeOptions& options : builderVariants()) {
      SCOPED_TRACE(scene.name + ", " + describe(options));
      KdTree tree = buildKdTree(scene.soup, options);
      std::map<std::uint32_t, int> stored = storedTriangles(tree);
      for (std::uint32_t i = 0; i < scene.soup.size(); ++i) {
        if (scene.soup.isNonFinite(i)) {
          EXPECT_EQ(stored.count(i), 0u) << "a non-finite triangle is in the tree";
          continue;
        }
        // Clipping may drop a zero-area triangle that lies along a cell edge only.
        Vec3 normal = cross(scene.soup.corners[i][1] - scene.soup.corners[i][0],
                            scene.soup.corners[i][2] - scene.soup.corners[i][0]);
        bool zero_area = dot(normal, normal) == 0;
        if (!zero_area) EXPECT_GE(stored[i], 1) << "triangle " << i << " is lost";
        if (options.straddle == StraddlePolicy::node) EXPECT_EQ(stored[i], 1) << "triangle " << i;
      }
      EXPECT_LE(tree.references, std::max<std::size_t>(16 * scene.soup.size(), 1u << 20) + 1024);
      EXPECT_LT(tree.max_depth, 200u);
    }
  }
}

// With leaf blocks every leaf's run begins a block, the blocks hold the
// run's triangles, corner and edges exact, and the lanes no run covers hold
// NaN, which no ray hits.
template <typename Lanes>
void expectLeafBlocksHoldTheLeaves(const KdTree& tree, const TriangleSoup& soup) {
  constexpr std::uint32_t kWidth = Lanes::kWidth;
  const LeafBlocks<TriangleBlock<Lanes>>& blocks = tree.leafBlocks(Lanes());
  ASSERT_EQ(blocks.size(), (tree.triangle_indices.size() + kWidth - 1) / kWidth);
  std::vector<bool> covered(kWidth * blocks.size(), false);
  for (const KdNode& node : tree.nodes) {
    if (!node.isLeaf() || node.leafTriangles().count == 0) continue;
    const TriangleRun run = node.leafTriangles();
    EXPECT_EQ(run.first % kWidth, 0u);
    for (std::uint32_t i = run.first; i < run.first + run.count; ++i) {
      covered[i] = true;
      const TriangleBlock<Lanes>& block = blocks[i / kWidth];
      const int lane = static_cast<int>(i % kWidth);
      const std::uint32_t triangle = tree.triangle_indices[i];
      const auto& c = soup.corners[triangle];
      for (int axis = 0; axis < 3; ++axis) {
        EXPECT_EQ(block.a[axis][lane], c[0][axis]);
        EXPECT_EQ(block.e1[axis][lane], c[1][axis] - c[0][axis]);
        EXPECT_EQ(block.e2[axis][lane], c[2][axis] - c[0][axis]);
      }
    }
  }
  for (std::size_t i = 0; i < covered.size(); ++i) {
    if (covered[i]) continue;
    const TriangleBlock<Lanes>& block = blocks[i / kWidth];
    const std::size_t lane = i % kWidth;
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_TRUE(std::isnan(block.a[axis][lane])) << "lane " << i;
      EXPECT_TRUE(std::isnan(block.e1[axis][lane])) << "lane " << i;
      EXPECT_TRUE(std::isnan(block.e2[axis][lane])) << "lane " << i;
    }
  }
}

TEST(KdStructure, LeafBlocksHoldEachLeafsTrianglesFromABlocksStart) {
  int trees = 0;
  for (const NamedScene& scene : differentialScenes()) {
    for (KdTreeOptions options : builderVariants()) {
      if (options.leaf_block_width == 0) continue;
      for (unsigned width : {4u, 8u}) {
        options.leaf_block_width = width;
        SCOPED_TRACE(scene.name + ", " + describe(options));
        const KdTree tree = buildKdTree(scene.soup, options);
        EXPECT_EQ(tree.leafBlocks(Lanes4()).empty(), width != 4 || tree.triangle_indices.empty());
        EXPECT_EQ(tree.leafBlocks(Lanes8()).empty(), width != 8 || tree.triangle_indices.empty());
        if (width == 4) expectLeafBlocksHoldTheLeaves<Lanes4>(tree, scene.soup);
        else expectLeafBlocksHoldTheLeaves<Lanes8>(tree, scene.soup);
        ++trees;
      }
    }
  }
  EXPECT_GT(trees, 10);
}

// Leaves of up to a block's triangles cost one block test, so the SAH
// makes fewer, fuller leaves, the more so the wider the blocks.
TEST(KdStructure, LeafBlocksMakeFewerFullerLeaves) {
  const TriangleSoup teapot(makeTeapot(10));
  KdTreeOptions options = fastOptions();
  options.termination_factor = 1;  // the greedy SAH
  const auto per_leaf = [](const KdTree& tree) {
    std::size_t full = 0;
    for (const KdNode& node : tree.nodes) full += node.isLeaf() && node.leafTriangles().count > 0;
    return static_cast<double>(tree.references) / static_cast<double>(full);
  };
  const KdTree single = buildKdTree(teapot, options);
  options.leaf_block_width = 4;
  const KdTree four = buildKdTree(teapot, options);
  options.leaf_block_width = 8;
  const KdTree eight = buildKdTree(teapot, options);
  EXPECT_LT(four.nodes.size(), single.nodes.size() * 3 / 4);
  EXPECT_LT(eight.nodes.size(), four.nodes.size() * 3 / 4);
  EXPECT_GT(per_leaf(four), 1.5 * per_leaf(single));
  EXPECT_GT(per_leaf(eight), 1.3 * per_leaf(four));
}

TEST(KdStructure, ClassicMatchesTheAssignmentsLeafBound) {
  // Straddle=node with the middle split: leaves hold fewer than 16.
  NamedScene teapot = differentialScenes().front();
  KdTree tree = buildKdTree(teapot.soup, classicOptions());
  std::size_t leaves = 0;
  for (const KdNode& node : tree.nodes)
    if (node.isLeaf() && node.leafTriangles().count > 0) {
      ++leaves;
      EXPECT_LT(node.leafTriangles().count, 16u);
    }
  EXPECT_GT(leaves, 150u);
}

// Two triangles meeting along the diagonal of their box: no event plane
// lies inside it, so the greedy SAH keeps them in one leaf; the middle
// split that fast's termination factor allows begins to part them.
TEST(KdStructure, TerminationFactorPartsTrianglesMeetingAlongADiagonal) {
  TriangleSoup quad;
  // A quad of a surface, slightly tilted, cut along its diagonal.
  quad.corners = {{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0.1f)}, {Vec3(0, 0, 0), Vec3(1, 1, 0.1f), Vec3(0, 1, 0.1f)}};
  KdTreeOptions options = fastOptions();
  options.termination_factor = 1;
  KdTree greedy = buildKdTree(quad, options);
  ASSERT_EQ(greedy.nodes.size(), 1u);
  EXPECT_EQ(greedy.nodes[0].leafTriangles().count, 2u);

  KdTree refined = buildKdTree(quad, fastOptions());
  std::size_t single_triangle_leaves = 0;
  for (const KdNode& node : refined.nodes)
    single_triangle_leaves += node.isLeaf() && node.leafTriangles().count == 1;
  EXPECT_GT(single_triangle_leaves, 0u);
}

// Identical triangles cannot be parted: every split costs more than the
// leaf, and only a few such splits are made in a row.
TEST(KdStructure, TerminationFactorStopsOnTrianglesNoPlaneCanPart) {
  TriangleSoup copies;
  copies.corners.assign(1000, {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 1)});
  KdTree tree = buildKdTree(copies, fastOptions());
  // At most six splits copy them all (besides those cutting off empty space).
  EXPECT_LE(tree.triangle_indices.size(), 64 * copies.size());
  EXPECT_LT(tree.nodes.size(), 1000u);
}

// Two trees node for node: nodes, references, inner lists, boxes, figures.
void expectSameTree(const KdTree& a, const KdTree& b) {
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  for (std::size_t i = 0; i < a.nodes.size(); ++i) {
    EXPECT_EQ(a.nodes[i].bits, b.nodes[i].bits) << "node " << i;
    EXPECT_EQ(a.nodes[i].first, b.nodes[i].first) << "node " << i;
  }
  EXPECT_EQ(a.triangle_indices, b.triangle_indices);
  ASSERT_EQ(a.inner_lists.size(), b.inner_lists.size());
  for (std::size_t i = 0; i < a.inner_lists.size(); ++i) {
    EXPECT_EQ(a.inner_lists[i].first, b.inner_lists[i].first);
    EXPECT_EQ(a.inner_lists[i].count, b.inner_lists[i].count);
  }
  ASSERT_EQ(a.boxes.size(), b.boxes.size());
  for (std::size_t i = 0; i < a.boxes.size(); ++i)
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_EQ(a.boxes[i].lo[axis], b.boxes[i].lo[axis]);
      EXPECT_EQ(a.boxes[i].hi[axis], b.boxes[i].hi[axis]);
    }
  EXPECT_EQ(a.leaves, b.leaves);
  EXPECT_EQ(a.max_depth, b.max_depth);
}

// Subtrees built on other threads are appended where one thread writes
// them: the same tree, node for node.
TEST(KdStructure, ParallelBuildGivesTheSameTree) {
  const TriangleSoup soup(makeTeapot(20));
  for (auto [straddle, binned_above] : {std::pair{StraddlePolicy::node, 0u}, std::pair{StraddlePolicy::clip, 0u},
                                        std::pair{StraddlePolicy::node, 256u}, std::pair{StraddlePolicy::clip, 256u}}) {
    SCOPED_TRACE(toString(straddle) + ", binned above " + std::to_string(binned_above));
    KdTreeOptions options = fastOptions();
    options.straddle = straddle;
    options.bounds = ChildBounds::tight;
    options.binned_above = binned_above;
    options.build_threads = 1;
    const KdTree one = buildKdTree(soup, options);
    options.build_threads = 4;
    expectSameTree(one, buildKdTree(soup, options));
  }
}

// The leaves holding triangles in the subtree at n, with their cells.
void leavesWithTriangles(const KdTree& tree, std::uint32_t n, const Bounds3& cell,
                         std::vector<std::pair<TriangleRun, Bounds3>>& leaves) {
  const KdNode& node = tree.nodes[n];
  if (node.isLeaf()) {
    if (!node.isEmptyLeaf()) leaves.push_back({node.leafTriangles(), cell});
    return;
  }
  const auto [below, above] = cell.halves(node.axis(), node.split);
  leavesWithTriangles(tree, n + 1, below, leaves);
  leavesWithTriangles(tree, node.aboveChild(), above, leaves);
}

// A cluster's lanes are the leaves with triangles of the subtree it stands
// for, in depth-first order; each lane's box holds the points of its
// leaf's triangles within the leaf's cell.
void expectClusterHoldsItsLeaves(const KdTree& tree, const TriangleSoup& soup, LeafClusterRun cluster,
                                 const std::vector<std::pair<TriangleRun, Bounds3>>& leaves, std::mt19937& random) {
  ASSERT_EQ(cluster.leaves, leaves.size());
  for (std::uint32_t k = 0; k < cluster.leaves; ++k) {
    const LeafBoxBlock& block = tree.cluster_blocks.at(cluster.first_block + k / LeafBoxBlock::kWidth);
    const std::uint32_t lane = k % LeafBoxBlock::kWidth;
    const auto& [run, leaf_cell] = leaves[k];
    EXPECT_EQ(block.runs[lane].first, run.first);
    EXPECT_EQ(block.runs[lane].count, run.count);
    for (std::uint32_t i = run.first; i < run.first + run.count; ++i) {
      const auto& c = soup.corners[tree.triangle_indices[i]];
      const Bounds3 bounds = soup.bounds(tree.triangle_indices[i]);
      for (int sample = 0; sample < 16; ++sample) {
        float u = std::uniform_real_distribution<float>(0, 1)(random), v = std::uniform_real_distribution<float>(0, 1)(random);
        if (u + v > 1) u = 1 - u, v = 1 - v;
        // A point of the triangle (kept in its bounds, which rounding could
        // leave), where it lies in the leaf's cell.
        Vec3 p = sample < 3 ? c[sample] : c[0] + (c[1] - c[0]) * u + (c[2] - c[0]) * v;
        bool in_cell = true;
        for (int axis = 0; axis < 3; ++axis) {
          p[axis] = std::clamp(p[axis], bounds.lo[axis], bounds.hi[axis]);
          in_cell = in_cell && leaf_cell.lo[axis] <= p[axis] && p[axis] <= leaf_cell.hi[axis];
        }
        if (!in_cell) continue;
        for (int axis = 0; axis < 3; ++axis) {
          EXPECT_LE(block.lo[axis][lane], p[axis]);
          EXPECT_GE(block.hi[axis][lane], p[axis]);
        }
      }
    }
  }
}

// The subtrees a cluster group at n would hold, with their cells: those
// with at most the limit of leaves with triangles, below more (a leaf with
// triangles among them, a cluster of one leaf).
void clusterRoots(const KdTree& tree, std::uint32_t n, const Bounds3& cell,
                  std::vector<std::pair<std::uint32_t, Bounds3>>& roots) {
  const KdNode& node = tree.nodes[n];
  std::vector<std::pair<TriangleRun, Bounds3>> leaves;
  leavesWithTriangles(tree, n, cell, leaves);
  if (leaves.empty()) return;
  if (node.isLeaf() || leaves.size() <= tree.options.leaf_cluster_size) {
    roots.push_back({n, cell});
    return;
  }
  const auto [below, above] = cell.halves(node.axis(), node.split);
  clusterRoots(tree, n + 1, below, roots);
  clusterRoots(tree, node.aboveChild(), above, roots);
}

// A group's lanes are the clusters of the subtree it stands for, in
// depth-first order, each lane's box the bounds of its cluster's leaves'
// boxes.
void expectGroupHoldsItsClusters(const KdTree& tree, const TriangleSoup& soup, ClusterGroupRun group,
                                 const std::vector<std::pair<std::uint32_t, Bounds3>>& roots, std::mt19937& random) {
  ASSERT_EQ(group.clusters, roots.size());
  EXPECT_GE(group.clusters, 2u);
  EXPECT_LE(group.clusters, tree.options.cluster_group_size);
  for (std::uint32_t k = 0; k < group.clusters; ++k) {
    const ClusterBoxBlock& block = tree.cluster_groups.at(group.first_block + k / ClusterBoxBlock::kWidth);
    const std::uint32_t lane = k % ClusterBoxBlock::kWidth;
    std::vector<std::pair<TriangleRun, Bounds3>> leaves;
    leavesWithTriangles(tree, roots[k].first, roots[k].second, leaves);
    const LeafClusterRun cluster = block.runs[lane];
    expectClusterHoldsItsLeaves(tree, soup, cluster, leaves, random);
    for (int axis = 0; axis < 3; ++axis) {
      float lo = std::numeric_limits<float>::infinity(), hi = -lo;
      for (std::uint32_t leaf = 0; leaf < cluster.leaves; ++leaf) {
        const LeafBoxBlock& leaf_block = tree.cluster_blocks.at(cluster.first_block + leaf / LeafBoxBlock::kWidth);
        lo = std::min(lo, leaf_block.lo[axis][leaf % LeafBoxBlock::kWidth]);
        hi = std::max(hi, leaf_block.hi[axis][leaf % LeafBoxBlock::kWidth]);
      }
      EXPECT_EQ(block.lo[axis][lane], lo);
      EXPECT_EQ(block.hi[axis][lane], hi);
    }
  }
}

// The upper tree's nodes, as single rays or packets walk them.
struct UpperTree {
  const std::vector<KdNode>& nodes;
  unsigned group_limit;  // the cluster groups' (0: none)
};

// Walks the upper tree (from top) beside the tree's nodes (from node, cell
// given): the same nodes down to the clusters, each standing for a subtree
// of at most the limit of leaves with triangles, below more, and with
// cluster groups, down to the groups, each standing for a subtree of two
// to the limit of clusters, below more.
void expectClusterNodesFollowTheTree(const KdTree& tree, const TriangleSoup& soup, const UpperTree& upper,
                                     std::uint32_t top, std::uint32_t node, const Bounds3& cell,
                                     std::mt19937& random, int& clusters, int& groups) {
  const KdNode& t = upper.nodes.at(top);
  const KdNode& n = tree.nodes[node];
  std::vector<std::pair<TriangleRun, Bounds3>> leaves;
  leavesWithTriangles(tree, node, cell, leaves);
  std::vector<std::pair<std::uint32_t, Bounds3>> roots;
  clusterRoots(tree, node, cell, roots);
  if (t.isClusterGroup()) {
    ++groups;
    EXPECT_FALSE(n.isLeaf());
    EXPECT_GT(upper.group_limit, 0u);
    expectGroupHoldsItsClusters(tree, soup, t.clusterGroup(), roots, random);
    return;
  }
  if (t.isCluster()) {
    ++clusters;
    EXPECT_FALSE(n.isLeaf());
    EXPECT_LE(leaves.size(), tree.options.leaf_cluster_size);
    expectClusterHoldsItsLeaves(tree, soup, t.cluster(), leaves, random);
    return;
  }
  ASSERT_EQ(t.isLeaf(), n.isLeaf());
  EXPECT_EQ(t.bits & 3u, n.bits & 3u);
  EXPECT_EQ(t.first, n.first);  // the split, or the leaf's first reference
  if (n.isLeaf()) {
    EXPECT_EQ(t.bits, n.bits);
    return;
  }
  EXPECT_GT(leaves.size(), tree.options.leaf_cluster_size);  // else a cluster would stand for it
  // Else a group would stand for it.
  EXPECT_TRUE(roots.size() < 2 || roots.size() > upper.group_limit);
  const auto [below, above] = cell.halves(n.axis(), n.split);
  expectClusterNodesFollowTheTree(tree, soup, upper, top + 1, node + 1, below, random, clusters, groups);
  expectClusterNodesFollowTheTree(tree, soup, upper, t.aboveChild(), n.aboveChild(), above, random, clusters, groups);
}

// Leaf clusters and their groups leave the tree as it was and give single
// rays its upper part down to them.
TEST(KdStructure, LeafClustersStandForSmallSubtrees) {
  int clusters = 0, groups = 0;
  std::mt19937 random(5);
  for (const NamedScene& scene : differentialScenes()) {
    for (unsigned limit : {1u, 8u, 32u}) {
      for (unsigned group_limit : {0u, 2u, 8u, 32u}) {
        KdTreeOptions options = quickestOptions(kQuickestLargeScene);
        options.leaf_cluster_size = limit;
        options.cluster_group_size = group_limit;
        SCOPED_TRACE(scene.name + ", " + describe(options));
        const KdTree tree = buildKdTree(scene.soup, options);
        options.leaf_cluster_size = options.cluster_group_size = 0;
        options.cluster_ropes = false;  // ropes join the cells above clusters
        // Packets search clusters only where there are some.
        options.packet_cluster_width = options.occlusion_packet_cluster_width = 0;
        const KdTree plain = buildKdTree(scene.soup, options);
        expectSameTree(tree, plain);
        EXPECT_TRUE(plain.cluster_nodes.empty() && plain.cluster_blocks.empty() && plain.cluster_groups.empty());
        expectClusterNodesFollowTheTree(tree, scene.soup, {tree.cluster_nodes, group_limit}, 0, 0, tree.boxes[0],
                                        random, clusters, groups);
        // Nearest-hit packets walk the upper tree down to the clusters alone.
        if (group_limit == 0) EXPECT_TRUE(tree.cluster_groups.empty() && tree.nearest_packet_nodes.empty());
        int packet_groups = 0;
        expectClusterNodesFollowTheTree(tree, scene.soup, {tree.nearestPacketNodes(), 0}, 0, 0, tree.boxes[0], random,
                                        clusters, packet_groups);
        EXPECT_EQ(packet_groups, 0);
      }
    }
  }
  EXPECT_GT(clusters, 100);
  EXPECT_GT(groups, 100);
}

// Whether cell b lies beyond the face (axis, side) of cell and holds all
// of it.
bool holdsFace(const Bounds3& b, const Bounds3& cell, int axis, int side) {
  if ((side == 1 ? b.lo[axis] : b.hi[axis]) != (side == 1 ? cell.hi[axis] : cell.lo[axis])) return false;
  for (int other = 0; other < 3; ++other)
    if (other != axis && !(b.lo[other] <= cell.lo[other] && cell.hi[other] <= b.hi[other])) return false;
  return true;
}

// Each node of the single rays' knows its cell, and each rope leads across
// its face: to none for a face on the scene's box, otherwise to a node
// beyond the face holding all of it, whose children do not, unless the
// child would lie in the face's plane or touch its edge (where the
// traversal from the parent searches both sides of the plane).
void expectRopesLeadAcrossFaces(const KdTree& tree, std::uint32_t node, const Bounds3& cell, int& ropes) {
  const NodeRopes& r = tree.cluster_ropes.at(node);
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_EQ(r.cell.lo[axis], cell.lo[axis]);
    EXPECT_EQ(r.cell.hi[axis], cell.hi[axis]);
  }
  const Bounds3& scene = tree.boxes[0];
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      const std::uint32_t beyond = r.beyond[axis][side];
      const float face = side == 1 ? cell.hi[axis] : cell.lo[axis];
      if (face == (side == 1 ? scene.hi[axis] : scene.lo[axis])) {
        EXPECT_EQ(beyond, NodeRopes::kNone);
        continue;
      }
      ASSERT_LT(beyond, tree.cluster_ropes.size());
      const Bounds3& b = tree.cluster_ropes[beyond].cell;
      EXPECT_TRUE(holdsFace(b, cell, axis, side)) << "node " << node << " axis " << axis << " side " << side;
      ++ropes;
      const KdNode& n = tree.cluster_nodes[beyond];
      if (n.isLeaf()) continue;
      const int split_axis = n.axis();
      const bool in_plane = split_axis == axis && n.split == face;
      const bool touches = split_axis != axis && (n.split == cell.lo[split_axis] || n.split == cell.hi[split_axis]);
      if (in_plane || touches) continue;
      const auto [below, above] = b.halves(split_axis, n.split);
      EXPECT_FALSE(holdsFace(below, cell, axis, side) || holdsFace(above, cell, axis, side))
          << "node " << node << ": a smaller node beyond the face";
    }
  }
  const KdNode& n = tree.cluster_nodes[node];
  if (n.isLeaf()) return;
  const auto [below, above] = cell.halves(n.axis(), n.split);
  expectRopesLeadAcrossFaces(tree, node + 1, below, ropes);
  expectRopesLeadAcrossFaces(tree, n.aboveChild(), above, ropes);
}

TEST(KdStructure, RopesLeadToTheSmallestNodeBeyondEachFace) {
  int ropes = 0;
  for (const NamedScene& scene : differentialScenes()) {
    for (unsigned limit : {1u, 8u, 32u}) {
      KdTreeOptions options = quickestOptions(0);
      options.leaf_cluster_size = limit;
      SCOPED_TRACE(scene.name + ", " + describe(options));
      const KdTree tree = buildKdTree(scene.soup, options);
      ASSERT_EQ(tree.cluster_ropes.size(), tree.cluster_nodes.size());
      expectRopesLeadAcrossFaces(tree, 0, tree.boxes[0], ropes);
      options.cluster_ropes = false;
      EXPECT_TRUE(buildKdTree(scene.soup, options).cluster_ropes.empty());
    }
  }
  EXPECT_GT(ropes, 1000);
}

// A rope never passes over a child of no width in its face's plane, which
// may hold triangles lying in the plane: here a tree made by hand, its
// root split at x = 4, the cell beyond that plane split at x = 4 again,
// its child of no width holding a square in the plane. A ray from the cell
// below the plane, starting there after a hit in it, meets the square
// where it leaves its cell.
TEST(KdStructure, RopesKeepChildrenOfNoWidthInTheirFacesPlane) {
  TriangleSoup soup;
  soup.corners.push_back({Vec3(1, 1, 1), Vec3(3, 1, 1), Vec3(1, 3, 1)});    // below x = 4
  soup.corners.push_back({Vec3(4, 0, 0), Vec3(4, 10, 0), Vec3(4, 0, 10)});  // in x = 4
  soup.corners.push_back({Vec3(7, 1, 1), Vec3(9, 1, 1), Vec3(7, 3, 1)});    // beyond x = 4
  KdTree tree;
  tree.options = quickestOptions(0);
  tree.options.leaf_block_width = 0;
  tree.options.leaf_cluster_size = 1;
  tree.options.cluster_group_size = 0;  // a group would stand for the three leaves
  tree.boxes.push_back(Bounds3(Vec3(0, 0, 0), Vec3(10, 10, 10)));
  tree.triangle_indices = {0, 1, 2};
  tree.nodes.resize(5);
  tree.nodes[0].makeInner(0, 4, 2);
  tree.nodes[1].makeLeaf({0, 1});
  tree.nodes[2].makeInner(0, 4, 4);
  tree.nodes[3].makeLeaf({1, 1});  // the child of no width, x from 4 to 4
  tree.nodes[4].makeLeaf({2, 1});
  tree.max_depth = 2;
  addLeafClusters(tree, soup);
  addClusterRopes(tree);
  ASSERT_EQ(tree.cluster_nodes.size(), 5u);  // the same nodes: no subtree has one leaf with triangles
  EXPECT_EQ(tree.cluster_ropes[1].beyond[0][1], 2u);  // not 4, the wide child beyond
  const KdAccelerator accelerator(soup, std::move(tree));
  auto context = accelerator.makeContext<false>();
  Hit hit;
  ASSERT_TRUE(accelerator.nearestHit<MollerTrumboreTest>({Vec3(1.5f, 1.5f, 5), Vec3(0, 0, -1)},
                                                         std::numeric_limits<float>::infinity(), hit, context));
  EXPECT_EQ(hit.triangle, 0u);
  EXPECT_EQ(context.last_hit_node, 1u);
  ASSERT_TRUE(accelerator.nearestHit<MollerTrumboreTest>({Vec3(2, 5, 5), Vec3(1, 0.1f, -0.5f)},
                                                         std::numeric_limits<float>::infinity(), hit, context));
  EXPECT_EQ(hit.triangle, 1u);
  EXPECT_FLOAT_EQ(hit.t, 2);
}

// The leaf blocks are filled by the build's threads, each a share of the
// nodes and the blocks their leaves hold (kParallelBlocks: from 16,384
// blocks): the same blocks, byte for byte, as one thread fills, the lanes
// that no leaf covers (the padding, and inner lists with straddle=node)
// empty.
TEST(KdStructure, LeafBlocksAreTheSameWhateverTheThreads) {
  const TriangleSoup soup(makeTeapot(40));
  for (auto [straddle, width] : {std::pair{StraddlePolicy::clip, 8u}, std::pair{StraddlePolicy::node, 4u}}) {
    SCOPED_TRACE(toString(straddle) + ", blocks of " + std::to_string(width));
    KdTreeOptions options = fastOptions();
    options.straddle = straddle;
    options.leaf_block_width = width;
    options.build_threads = 1;
    const KdTree one = buildKdTree(soup, options);
    options.build_threads = 3;
    const KdTree three = buildKdTree(soup, options);
    expectSameTree(one, three);
    const auto bytes = [](const auto& blocks) {
      const auto* data = reinterpret_cast<const unsigned char*>(blocks.data());
      return std::vector<unsigned char>(data, data + blocks.size() * sizeof(blocks[0]));
    };
    if (width == 4) {
      ASSERT_GE(three.blocks4.size(), std::size_t(1) << 14);
      EXPECT_TRUE(bytes(one.blocks4) == bytes(three.blocks4));
      expectLeafBlocksHoldTheLeaves<Lanes4>(three, soup);
    } else {
      ASSERT_GE(three.blocks8.size(), std::size_t(1) << 14);
      EXPECT_TRUE(bytes(one.blocks8) == bytes(three.blocks8));
      expectLeafBlocksHoldTheLeaves<Lanes8>(three, soup);
    }
  }
}

// An empty node is a leaf whatever the leaf size. The child of a split
// that cuts off empty space reuses the positions its parent tallied, so
// the empty child, built first where it lies below, must tally none of
// its own: leaf sizes 0 and 1 give the same tree.
TEST(KdStructure, EmptyNodesAreLeavesWhateverTheLeafSize) {
  const TriangleSoup soup(makeTeapot(10));
  KdTreeOptions options = fastOptions();
  options.build_threads = 1;
  const KdTree one = buildKdTree(soup, options);
  options.leaf_size = 0;
  expectSameTree(one, buildKdTree(soup, options));
}

// The SAH's own measure of a tree: the expected cost of a ray through the
// scene box, each node's steps and each leaf's tests weighted by the
// chance that a ray through the scene box meets the node's cell.
double expectedCost(const KdTree& tree, const KdTreeOptions& options, std::uint32_t node, const Bounds3& cell,
                    double root_area) {
  const double chance = cell.surfaceArea() / root_area;
  const KdNode& n = tree.nodes[node];
  if (n.isLeaf()) return chance * options.intersection_cost * options.leafTests(n.leafTriangles().count);
  const auto [below, above] = cell.halves(n.axis(), n.split);
  return chance * options.traversal_cost + expectedCost(tree, options, node + 1, below, root_area) +
         expectedCost(tree, options, n.aboveChild(), above, root_area);
}

// Binned planes lie within a bin (a 1024th of the node) of the exact ones:
// with the upper levels of a 25,000-triangle teapot binned, the bench's
// tree costs about what the exact one does by the SAH's own measure.
TEST(KdStructure, BinnedUpperLevelsCostAboutWhatTheExactOnesDo) {
  const TriangleSoup soup(makeTeapot(20));
  Bounds3 scene_box;
  initialReferences(soup, scene_box);
  KdTreeOptions options = fastOptions();
  options.termination_factor = 1;
  options.extra_depth = 0;
  options.empty_bonus = 0.3f;
  options.leaf_block_width = 8;
  options.intersection_cost = 1;
  const KdTree exact = buildKdTree(soup, options);
  options.binned_above = 1024;
  const KdTree binned = buildKdTree(soup, options);
  EXPECT_NE(binned.nodes.size(), exact.nodes.size());  // the upper levels did change
  const double area = scene_box.surfaceArea();
  const double exact_cost = expectedCost(exact, options, 0, scene_box, area);
  const double binned_cost = expectedCost(binned, options, 0, scene_box, area);
  EXPECT_LT(binned_cost, 1.02 * exact_cost) << "exact " << exact_cost;
  EXPECT_GT(binned_cost, 0.98 * exact_cost) << "exact " << exact_cost;
}

// Counts the nodes where `pruned` has a leaf and `full` splits, expecting
// the same splits everywhere above them.
int expectPrunedTree(const KdTree& pruned, std::uint32_t p, const KdTree& full, std::uint32_t f) {
  const KdNode& a = pruned.nodes[p];
  const KdNode& b = full.nodes[f];
  if (a.isLeaf()) return b.isLeaf() ? 0 : 1;
  EXPECT_FALSE(b.isLeaf()) << "node " << p;
  if (b.isLeaf()) return 0;
  EXPECT_EQ(a.axis(), b.axis()) << "node " << p;
  EXPECT_EQ(a.split, b.split) << "node " << p;
  return expectPrunedTree(pruned, p + 1, full, f + 1) + expectPrunedTree(pruned, a.aboveChild(), full, b.aboveChild());
}

// A termination factor below 1 makes a leaf of each node whose best split
// saves less than that share of its leaf's cost: the greedy tree (factor
// 1) cut short, its splits unchanged above, fewer nodes the lower the
// factor.
TEST(KdStructure, TerminationFactorBelowOnePrunesTheGreedyTree) {
  for (int tess : {10, 20}) {
    const TriangleSoup soup(makeTeapot(tess));
    KdTreeOptions options = quickestOptions(soup.size());
    options.build_threads = 1;
    const KdTree greedy = buildKdTree(soup, options);
    std::size_t nodes = greedy.nodes.size();
    for (float factor : {0.95f, 0.9f, 0.8f}) {
      options.termination_factor = factor;
      const KdTree pruned = buildKdTree(soup, options);
      EXPECT_LT(pruned.nodes.size(), nodes) << "factor " << factor << ", tess " << tess;
      nodes = pruned.nodes.size();
      EXPECT_GT(expectPrunedTree(pruned, 0, greedy, 0), 0) << "factor " << factor << ", tess " << tess;
    }
  }
}

TEST(KdStructure, EmptySceneGivesAnEmptyLeaf) {
  TriangleSoup empty;
  for (const KdTreeOptions& options : builderVariants()) {
    KdTree tree = buildKdTree(empty, options);
    ASSERT_EQ(tree.nodes.size(), 1u);
    EXPECT_TRUE(tree.nodes[0].isLeaf());
    EXPECT_EQ(tree.nodes[0].leafTriangles().count, 0u);
  }
}

// A split's cost with rays starting inside the node weighted in: each
// child's probability is the outside rays' area share mixed with its share
// of the triangles, weight 1 giving each half. The unit cube, split at a
// quarter of x: areas 2 (1 + 0.25 * 2) / 6 = 0.5 below and 5 / 6 above.
TEST(KdStructure, OriginWeightMixesTheChildrensTriangleShares) {
  KdTreeOptions options = fastOptions();  // no leaf blocks: a leaf's tests are its triangles
  options.traversal_cost = 1;
  options.intersection_cost = 1.5f;
  const Bounds3 cube(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const float plain = SplitCost(options, cube, 0, 10)(0.25f, std::int32_t{3}, std::int32_t{8});
  EXPECT_NEAR(plain, 1 + 1.5f * (0.5f * 3 + 5.0f / 6 * 8), 1e-5f);
  options.origin_weight = 0;
  EXPECT_EQ(SplitCost(options, cube, 0, 10)(0.25f, std::int32_t{3}, std::int32_t{8}), plain);  // bit for bit
  options.origin_weight = 1;
  const float below = 0.5f * 0.5f + 0.5f * 0.3f, above = 0.5f * 5.0f / 6 + 0.5f * 0.8f;
  EXPECT_NEAR(SplitCost(options, cube, 0, 10)(0.25f, std::int32_t{3}, std::int32_t{8}),
              1 + 1.5f * (below * 3 + above * 8), 1e-5f);
}

TEST(KdStructure, SahSeparatesTwoDistantClusters) {
  // A tree that pays for empty space puts the first split between them.
  TriangleSoup soup;
  for (int i = 0; i < 50; ++i) {
    float x = float(i % 5) * 0.1f, y = float(i / 5) * 0.1f;
    soup.corners.push_back({Vec3(x, y, 0), Vec3(x + 0.1f, y, 0), Vec3(x, y + 0.1f, 0.05f)});
    soup.corners.push_back({Vec3(x + 100, y, 0), Vec3(x + 100.1f, y, 0), Vec3(x + 100, y + 0.1f, 0.05f)});
  }
  KdTreeOptions options = fastOptions();
  KdTree tree = buildKdTree(soup, options);
  ASSERT_FALSE(tree.nodes[0].isLeaf());
  EXPECT_EQ(tree.nodes[0].axis(), 0);
  EXPECT_GT(tree.nodes[0].split, 0.4f);
  EXPECT_LT(tree.nodes[0].split, 100.0f);
}

}  // namespace
}  // namespace kdtrace::testing
