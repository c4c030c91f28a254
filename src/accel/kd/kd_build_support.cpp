#include "accel/kd/kd_build_support.h"

#include "geometry/corner_registers.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace kdtrace {

std::vector<KdReference> initialReferences(const TriangleSoup& soup, Bounds3& scene_box) {
  static_assert(offsetof(Bounds3, hi) == sizeof(Vec3), "a box's six bounds lie in a row");
  std::vector<KdReference> references;
  references.reserve(soup.size());
  __m128 scene_lo, scene_hi;
  emptyBounds(scene_lo, scene_hi);
  for (std::uint32_t i = 0; i < soup.size(); ++i) {
    const CornerRegisters r = loadCorners(soup.corners[i]);
    if (!r.finite) continue;
    __m128 lo, hi;
    cornerBounds(r, lo, hi);
    KdReference& reference = references.emplace_back();
    reference.triangle = i;
    // lo's three lanes, then hi's over the fourth: (lo.z, hi.x, hi.y, hi.z).
    float* bounds = &reference.bounds.lo.x;
    _mm_storeu_ps(bounds, lo);
    _mm_storeu_ps(bounds + 2, _mm_shuffle_ps(_mm_shuffle_ps(lo, hi, _MM_SHUFFLE(0, 0, 2, 2)), hi,
                                             _MM_SHUFFLE(2, 1, 2, 0)));
    extendBy(scene_lo, scene_hi, lo, hi);
  }
  scene_box = toBounds(scene_lo, scene_hi);
  return references;
}

PartBounds boundsInChildren(const TriangleSoup& soup, std::uint32_t triangle, const Bounds3& reference, int axis,
                            float position, StraddlePolicy policy) {
  if (policy == StraddlePolicy::clip) return clippedPartBounds(soup.corners[triangle], reference, axis, position);
  PartBounds parts{reference, reference};
  parts.below.hi[axis] = std::min(reference.hi[axis], position);
  parts.above.lo[axis] = std::max(reference.lo[axis], position);
  return parts;
}

unsigned depthLimit(const KdTreeOptions& options, std::size_t triangles) {
  if (options.max_depth > 0) return options.max_depth;
  if (options.split == SplitMethod::middle && options.straddle == StraddlePolicy::node)
    return ~0u;
  // Leaves in blocks hold a block's triangles, not one: a tree over N
  // triangles needs the levels of one over N / w.
  const std::size_t leaves = triangles / std::max(1u, options.leaf_block_width);
  return 8 + static_cast<unsigned>(std::lround(1.3 * std::log2(std::max<std::size_t>(leaves, 1)))) +
         options.extra_depth;
}

KdTreeWriter::KdTreeWriter(const KdTreeOptions& options)
    : keeps_boxes_(options.traversal == Traversal::recursive || options.bounds == ChildBounds::tight) {
  tree_.options = options;
}

std::uint32_t KdTreeWriter::addNode(const Bounds3& box) {
  if (keeps_boxes_ || tree_.nodes.empty()) tree_.boxes.push_back(box);
  tree_.nodes.emplace_back();
  return static_cast<std::uint32_t>(tree_.nodes.size() - 1);
}

TriangleRun KdTreeWriter::appendTriangles(const std::vector<std::uint32_t>& triangles) {
  alignToBlock();
  TriangleRun run{static_cast<std::uint32_t>(tree_.triangle_indices.size()),
                  static_cast<std::uint32_t>(triangles.size())};
  tree_.triangle_indices.insert(tree_.triangle_indices.end(), triangles.begin(), triangles.end());
  tree_.references += triangles.size();
  return run;
}

void KdTreeWriter::alignToBlock() {
  const unsigned width = tree_.options.leaf_block_width;
  if (width == 0 || tree_.triangle_indices.empty()) return;
  while (tree_.triangle_indices.size() % width != 0)
    tree_.triangle_indices.push_back(tree_.triangle_indices.back());
}

void KdTreeWriter::setInnerTriangles(std::uint32_t node, const std::vector<std::uint32_t>& triangles) {
  if (triangles.empty()) return;
  if (tree_.inner_lists.size() <= node) tree_.inner_lists.resize(node + 1);
  tree_.inner_lists[node] = appendTriangles(triangles);
}

void KdTreeWriter::makeLeaf(std::uint32_t node, const std::vector<std::uint32_t>& triangles, unsigned depth) {
  // An empty leaf's run is {0, 0}, not where the references happen to end,
  // so that it is the same whichever writer (thread) wrote it.
  tree_.nodes[node].makeLeaf(triangles.empty() ? TriangleRun{} : appendTriangles(triangles));
  ++tree_.leaves;
  tree_.max_depth = std::max(tree_.max_depth, depth);
}

std::uint32_t KdTreeWriter::appendSubtree(KdTree&& subtree) {
  alignToBlock();
  const auto base_node = static_cast<std::uint32_t>(tree_.nodes.size());
  const auto base_reference = static_cast<std::uint32_t>(tree_.triangle_indices.size());
  for (KdNode node : subtree.nodes) {
    if (node.isLeaf()) {
      if (!node.isEmptyLeaf()) node.first += base_reference;
    } else {
      node.bits += base_node << 2;  // the above child's index
    }
    tree_.nodes.push_back(node);
  }
  if (!subtree.inner_lists.empty()) {
    tree_.inner_lists.resize(base_node);
    for (TriangleRun run : subtree.inner_lists) {
      if (run.count > 0) run.first += base_reference;
      tree_.inner_lists.push_back(run);
    }
  }
  if (keeps_boxes_) tree_.boxes.insert(tree_.boxes.end(), subtree.boxes.begin(), subtree.boxes.end());
  tree_.triangle_indices.insert(tree_.triangle_indices.end(), subtree.triangle_indices.begin(),
                                subtree.triangle_indices.end());
  tree_.leaves += subtree.leaves;
  tree_.references += subtree.references;
  tree_.max_depth = std::max(tree_.max_depth, subtree.max_depth);
  return base_node;
}

KdTree KdTreeWriter::finish() {
  if (!tree_.inner_lists.empty()) tree_.inner_lists.resize(tree_.nodes.size());
  tree_.boxes.shrink_to_fit();
  return std::move(tree_);
}

void KdTreeWriter::makeInner(std::uint32_t node, int axis, float split, std::uint32_t above_child) {
  tree_.nodes[node].makeInner(axis, split, above_child);
}

namespace {

// Trees with fewer blocks are filled on one thread: starting another costs
// more than it saves.
constexpr std::size_t kParallelBlocks = std::size_t(1) << 14;

// The first block of the first leaf with triangles among nodes [node, end),
// or no_leaf if there is none.
std::size_t firstLeafBlock(const KdTree& tree, std::size_t node, std::size_t end, std::size_t width, std::size_t no_leaf) {
  for (; node < end; ++node) {
    const KdNode& n = tree.nodes[node];
    if (n.isLeaf() && n.leafTriangles().count > 0) return n.leafTriangles().first / width;
  }
  return no_leaf;
}

// Fills blocks [first_block, end_block), which hold the runs of the leaves
// among nodes [first_node, end_node) and of no others: every lane emptied,
// then each run's set.
template <typename Block>
void fillLeafBlocks(const KdTree& tree, const TriangleSoup& soup, LeafBlocks<Block>& blocks, std::size_t first_node,
                    std::size_t end_node, std::size_t first_block, std::size_t end_block) {
  constexpr std::uint32_t kWidth = Block::kWidth;
  for (std::size_t k = first_block; k < end_block; ++k) blocks[k].clear();
  for (std::size_t node = first_node; node < end_node; ++node) {
    if (!tree.nodes[node].isLeaf()) continue;
    const TriangleRun run = tree.nodes[node].leafTriangles();
    for (std::uint32_t i = run.first; i < run.first + run.count; ++i) {
      const std::uint32_t triangle = tree.triangle_indices[i];
      blocks[i / kWidth].set(static_cast<int>(i % kWidth), soup.corners[triangle]);
    }
  }
}

// The blocks of a tree's leaves, its nodes shared out between the build's
// threads. Leaves lie in the order of their runs, and each run begins a
// block, so a share of the nodes fills a share of the blocks that no other
// touches: from its first leaf's first block to the next share's.
template <typename Block>
LeafBlocks<Block> makeLeafBlocks(const KdTree& tree, const TriangleSoup& soup) {
  constexpr std::size_t kWidth = Block::kWidth;
  LeafBlocks<Block> blocks((tree.triangle_indices.size() + kWidth - 1) / kWidth);
  const std::size_t nodes = tree.nodes.size();
  const std::size_t shares = blocks.size() < kParallelBlocks ? 1 : tree.options.buildThreadCount();
  std::vector<std::size_t> first_node(shares + 1), first_block(shares + 1, blocks.size());
  for (std::size_t s = 0; s <= shares; ++s) first_node[s] = nodes * s / shares;
  first_block[0] = 0;
  for (std::size_t s = shares - 1; s > 0; --s)
    first_block[s] = firstLeafBlock(tree, first_node[s], first_node[s + 1], kWidth, first_block[s + 1]);
  forEachShare(shares, [&](std::size_t s) {
    fillLeafBlocks<Block>(tree, soup, blocks, first_node[s], first_node[s + 1], first_block[s], first_block[s + 1]);
  });
  return blocks;
}

}  // namespace

void addLeafBlocks(KdTree& tree, const TriangleSoup& soup) {
  if (tree.options.leaf_block_width == 4) tree.blocks4 = makeLeafBlocks<TriangleBlock4>(tree, soup);
  if (tree.options.leaf_block_width == 8) tree.blocks8 = makeLeafBlocks<TriangleBlock8>(tree, soup);
}

std::vector<std::uint32_t> trianglesOf(const std::vector<KdReference>& references) {
  std::vector<std::uint32_t> triangles;
  triangles.reserve(references.size());
  for (const KdReference& r : references) triangles.push_back(r.triangle);
  return triangles;
}

Bounds3 tightBox(const std::vector<KdReference>& references, const Bounds3& cell) {
  Bounds3 box;
  for (const KdReference& r : references) box.extend(r.bounds);
  return box.isEmpty() ? box : Bounds3::intersection(box, cell);
}

}  // namespace kdtrace
