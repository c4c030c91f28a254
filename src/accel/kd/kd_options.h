#pragma once
// The choices that make a k-d tree variant: how nodes are split, where
// triangles that straddle a split go, which box a child gets, and how rays
// walk the tree. Each improvement the assignment's remarks name is one of
// them, so its effect can be measured alone.

#include <cstddef>
#include <cstdint>
#include <string>

namespace kdtrace {

enum class SplitMethod {
  middle,  // the middle of the node box's longest axis (the assignment)
  sah,     // the surface area heuristic, from events sorted once (remark 1)
};

enum class StraddlePolicy {
  node,  // kept in the inner node's own list (the assignment)
  both,  // in both children; a mailbox stops repeated tests (remark 4)
  clip,  // in both children, clipped to each child's box ("perfect splits", remark 4)
};

enum class ChildBounds {
  cell,   // the half of the parent's box
  tight,  // shrunk to the triangles the child holds (remark 2)
};

enum class Traversal {
  recursive,  // children first, then the node's list (the assignment)
  ordered,    // front to back with the slab test's parameters; stops early (remark 3)
};

struct KdTreeOptions {
  SplitMethod split = SplitMethod::middle;
  StraddlePolicy straddle = StraddlePolicy::node;
  ChildBounds bounds = ChildBounds::cell;
  Traversal traversal = Traversal::recursive;
  // Nodes with fewer triangles become leaves (middle split; the SAH
  // decides by cost, but never splits fewer than this).
  unsigned leaf_size = 16;
  // 0: 8 + 1.3 log2(N), as pbrt (N / w with leaf blocks of width w), plus
  // extra_depth. The middle split with straddle=node needs no limit:
  // rounding ends every chain of halvings.
  unsigned max_depth = 0;
  unsigned extra_depth = 0;
  // The SAH's costs: one traversal step, one intersection test, and the
  // discount for a split that cuts off empty space.
  float traversal_cost = 1.0f;
  float intersection_cost = 1.5f;
  float empty_bonus = 0.2f;
  // A node becomes a leaf when its best split costs termination_factor
  // times the leaf or more. 1 is the greedy SAH; below 1 it stops where a
  // split saves too little (the greedy tree cut short); above 1 it also makes
  // splits that cost a little more than the leaf but pay off further down,
  // such as the first of the two that part triangles meeting along a
  // diagonal of the cell, so that leaves hug the surface more closely.
  float termination_factor = 1.0f;
  // The weight, beside the rays coming from outside a node, of rays that
  // start inside it: shadow rays, which start on the surface (cf.
  // Fabianowski, Fowler and Dingliana, "A Cost Metric for Scene-Interior
  // Ray Origins", 2009, whose origins fill the volume). Such a ray starts
  // in a child with the probability of the child's share of the node's
  // triangles, not of its surface area, and tests all of the leaf it
  // starts in, however large. The SAH alone lets leaves on the surface
  // grow, their block tests being cheap for rays from outside. 0: the
  // plain SAH.
  float origin_weight = 0.0f;

  // 4 or 8: leaves as blocks of this many triangles, precomputed for one
  // SSE or AVX test of a ray against all of them (Möller-Trumbore; other
  // tests take the leaves' triangles one by one). The SAH then counts a
  // leaf's tests in blocks, so that a leaf of up to a block's triangles
  // costs what one does. 0: no blocks.
  unsigned leaf_block_width = 0;

  // Up to 32: the subtrees with at most this many leaves holding triangles
  // become leaf clusters (leaf_cluster.h), searched by their leaves' boxes
  // rather than by their splits. Needs the ordered traversal of cells with
  // straddlers in the children. 0: none.
  unsigned leaf_cluster_size = 0;

  // Up to 32, with leaf clusters: the subtrees of the single rays' nodes
  // holding from two to this many clusters become cluster groups
  // (leaf_cluster.h), searched by their clusters' boxes, eight to a block,
  // rather than by their splits and the empty cells between them; any-hit
  // packets searching clusters ray by ray search the groups so too, and
  // nearest-hit packets walk the nodes without groups. 0: none.
  unsigned cluster_group_size = 0;

  // 4 or 8, with leaf clusters: nearest-hit packets of at most this many
  // rays walk the single rays' nodes, the tree's upper part, and search
  // each cluster they reach ray by ray, as single rays do, rather than
  // walking its subtree together. On the largest scenes a packet's rays
  // have parted by then (a narrow packet's sooner), and the tree's own
  // nodes are more than the caches hold. 0: none.
  unsigned packet_cluster_width = 0;
  // The same for any-hit packets (shadow rays). Their rays start on the
  // surface, each in its own leaf, and part sooner than primary rays,
  // which meet the surface together.
  unsigned occlusion_packet_cluster_width = 0;

  // With leaf clusters: ropes on the single rays' nodes (cluster_ropes.h),
  // so that a single ray starting inside the scene, such as a shadow ray,
  // starts in the cluster (or leaf) where its thread's last nearest hit was
  // found (QueryContext::last_hit_node) when that node's cell holds its
  // origin, and walks on from cell to neighbouring cell.
  bool cluster_ropes = false;

  // The ordered traversal of single rays tests a ray that enters the
  // scene's box from outside against the six slabs of the face diagonals
  // around the triangles (diagonal_slabs.h), and searches no further when
  // it misses them. Packets do not: walking the empty cells such a ray
  // crosses costs a packet less per ray than the test, and a packet is
  // spared the walk only when all its rays miss.
  bool diagonal_slabs = false;

  // SAH nodes with at least this many references find their split among
  // the boundaries of bins over the node's box (one bin for every two
  // references, at most 1024 per axis), rather than at every event (0:
  // never). Binning a node takes one pass over its
  // references and needs no sorted events: the events are made and sorted
  // only for the subtrees below the threshold. Binned planes lie within a
  // bin of the exact ones, which matters little in nodes this large.
  unsigned binned_above = 0;

  // Threads building subtrees of the SAH tree and filling the leaf blocks
  // (0: all cores). The tree is the same, node for node, whatever the
  // number.
  unsigned build_threads = 0;
  unsigned buildThreadCount() const;  // build_threads, or the cores for 0

  bool usesMailbox() const { return straddle != StraddlePolicy::node; }

  // How a leaf's triangles count as tests: one per block with leaf blocks
  // (a shift, not a division, and no branch: the SAH's sweep asks at every
  // position, several positions at once).
  struct LeafTestCount {
    unsigned round_up = 0, shift = 0;
    template <typename Count>
    float operator()(Count triangles) const {
      return static_cast<float>((triangles + static_cast<Count>(round_up)) >> shift);
    }
  };
  LeafTestCount leafTestCount() const {
    const unsigned w = leaf_block_width;
    return w > 0 ? LeafTestCount{w - 1, static_cast<unsigned>(__builtin_ctz(w))} : LeafTestCount{};
  }
  // The tests a leaf of this many triangles costs.
  float leafTests(std::size_t triangles) const { return leafTestCount()(triangles); }
};

// The assignment's tree, exactly.
KdTreeOptions classicOptions();
// The best combination measured on the course scene: the fewest tests (at
// most 3 per hit or occluded shadow ray) at a trace time close to the
// quickest tree's.
KdTreeOptions fastOptions();

// Scenes of at least this many triangles are large to quickestOptions, of
// fewer than the second small.
constexpr std::size_t kQuickestLargeScene = std::size_t(1) << 19;
constexpr std::size_t kQuickestSmallScene = std::size_t(1) << 14;
// From this many triangles on, the quickest tree's any-hit packets of four
// (from the second, its nearest-hit packets of four too; from the third,
// all its packets of eight) search its leaf clusters ray by ray.
constexpr std::size_t kQuickestClusterOcclusionPackets4 = std::size_t(1) << 16;
constexpr std::size_t kQuickestClusterNearestPackets4 = std::size_t(1) << 18;
constexpr std::size_t kQuickestClusterPackets8 = std::size_t(1) << 20;
// The quickest trace measured, for a scene of this many triangles (the
// benchmark's tree), traced with Möller-Trumbore's test, whose test the
// leaf blocks are: fast without its refinement beyond the greedy SAH,
// with a larger bonus for cutting off empty space, leaves as blocks of
// eight, a block's test costed as one step (half a step on large scenes,
// two on small ones), nodes of 1024 triangles or more binned, leaf
// clusters of up to 32 leaves with ropes between the cells above them, and
// the face diagonals' slabs for single rays.
KdTreeOptions quickestOptions(std::size_t triangles);

std::string toString(SplitMethod);
std::string toString(StraddlePolicy);
std::string toString(ChildBounds);
std::string toString(Traversal);

}  // namespace kdtrace
