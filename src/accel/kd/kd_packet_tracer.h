#pragma once
// Four (SSE) or eight (AVX) rays at a time through a k-d tree of cells
// with ordered traversal (the fast preset), the course's optimised test or
// Möller-Trumbore's on all lanes at once (Wald's packet traversal). The rays must agree in the sign of every
// direction component, so that one order of children suits them all; a
// packet that disagrees, or has a zero component, drops to single rays.
// A packet no wider than KdTreeOptions::packet_cluster_width (any-hit
// packets: occlusion_packet_cluster_width) walks only the tree above its
// leaf clusters (any-hit packets: above the cluster groups, where the tree
// has them), and each ray searches the clusters it reaches as a single ray
// does.
//
// Answers are exactly the single-ray ones (same triangle, same t). No
// mailbox: a triangle met again in another leaf is tested again, which
// changes no answer (its t is the same, and ties keep the highest index).

#include "accel/kd/kd_accelerator.h"
#include "accel/kd/leaf_block_test.h"
#include "geometry/course_tests.h"
#include "geometry/moller_trumbore_test.h"
#include "geometry/optimized_test_packet.h"

#include <array>
#include <cmath>
#include <limits>
#include <type_traits>
#include <vector>

namespace kdtrace {

template <typename Lanes>
struct alignas(32) PacketEntry {
  Lanes t_enter, t_exit;
  std::uint32_t node;
};

// Test: OptimizedTest or MollerTrumboreTest.
template <typename Lanes, typename Test = OptimizedTest>
class KdPacketTracer {
public:
  static constexpr int kWidth = Lanes::kWidth;

  explicit KdPacketTracer(const KdAccelerator& accelerator)
      : accelerator_(accelerator), tree_(accelerator.tree()), soup_(accelerator.soup()),
        context_(accelerator.makeContext<false>()), stack_(tree_.max_depth + 2) {}

  // Whether the tree is one this tracer walks (cells, ordered); others go
  // through single rays.
  bool walksTree() const {
    return tree_.options.bounds == ChildBounds::cell && tree_.options.traversal == Traversal::ordered &&
           !tree_.nodes.empty();
  }

  // found[i]: whether rays[i] hits; hits[i] its nearest hit. Lanes with
  // active[i] false are left alone.
  void nearest(const std::array<Ray, kWidth>& rays, const std::array<bool, kWidth>& active,
               std::array<bool, kWidth>& found, std::array<Hit, kWidth>& hits) {
    query<false>(rays, active, std::array<float, kWidth>{infinities()}, found, hits);
  }

  // occluded[i]: whether anything meets rays[i] at 0 <= t <= t_max[i].
  void occluded(const std::array<Ray, kWidth>& rays, const std::array<bool, kWidth>& active,
                const std::array<float, kWidth>& t_max, std::array<bool, kWidth>& occluded) {
    std::array<Hit, kWidth> hits;
    query<true>(rays, active, t_max, occluded, hits);
  }

private:
  static std::array<float, kWidth> infinities() {
    std::array<float, kWidth> values;
    values.fill(std::numeric_limits<float>::infinity());
    return values;
  }

  // One direction sign per axis for all active rays (active_lanes: a bit
  // each), no component zero or beyond the float range.
  static bool coherent(const RayPacket<Lanes>& ray, int active_lanes, std::array<bool, 3>& positive) {
    const Lanes sign_bit = Lanes::broadcast(-0.0f), largest = Lanes::broadcast(std::numeric_limits<float>::max());
    const Lanes direction[3] = {ray.dx, ray.dy, ray.dz};
    for (int axis = 0; axis < 3; ++axis) {
      const Lanes size = andNot(sign_bit, direction[axis]);
      const int usable = (greater(size, Lanes::zero()) & lessEqual(size, largest)).mask();
      const int negative = direction[axis].mask() & active_lanes;
      if ((usable & active_lanes) != active_lanes || (negative != 0 && negative != active_lanes)) return false;
      positive[axis] = negative == 0;
    }
    return true;
  }

  // Each lane's interval [t_enter, t_exit] in the scene's box, the slab
  // test of Bounds3::intersect in the same operations (so the same bits as
  // a single ray's: a division, not a product with the inverse, and its
  // order of swap, max and min, which keep NaN out); empty (infinity,
  // -infinity) for a lane that misses the box or is inactive. No direction
  // component is zero here, so intersect's special case does not arise.
  void clipToSceneBox(const RayPacket<Lanes>& ray, int active_lanes, const Lanes& t_max, Lanes& t_enter,
                      Lanes& t_exit) const {
    const Bounds3& box = tree_.boxes[0];
    const Lanes origin[3] = {ray.ox, ray.oy, ray.oz}, direction[3] = {ray.dx, ray.dy, ray.dz};
    const Lanes slack = Lanes::broadcast(kSlabSlack);
    t_enter = Lanes::zero();
    t_exit = t_max;
    for (int axis = 0; axis < 3; ++axis) {
      const Lanes t0 = (Lanes::broadcast(box.lo[axis]) - origin[axis]) / direction[axis];
      const Lanes t1 = (Lanes::broadcast(box.hi[axis]) - origin[axis]) / direction[axis];
      const Lanes swap = greater(t0, t1);
      t_enter = max(select(swap, t1, t0), t_enter);
      t_exit = min(select(swap, t0, t1) * slack, t_exit);
    }
    const Lanes inside = lessEqual(t_enter, t_exit) & Lanes::fromBits(active_lanes);
    t_enter = select(inside, t_enter, Lanes::broadcast(std::numeric_limits<float>::infinity()));
    t_exit = select(inside, t_exit, Lanes::broadcast(-std::numeric_limits<float>::infinity()));
  }

  template <bool AnyHit>
  void singleRays(const std::array<Ray, kWidth>& rays, const std::array<bool, kWidth>& active,
                  const std::array<float, kWidth>& t_max, std::array<bool, kWidth>& found,
                  std::array<Hit, kWidth>& hits) {
    for (int i = 0; i < kWidth; ++i) {
      if (!active[i]) continue;
      found[i] = AnyHit ? accelerator_.occluded<Test>(rays[i], t_max[i], context_)
                        : accelerator_.nearestHit<Test>(rays[i], t_max[i], hits[i], context_);
    }
  }

  template <bool AnyHit>
  void query(const std::array<Ray, kWidth>& rays, const std::array<bool, kWidth>& active,
             const std::array<float, kWidth>& t_max, std::array<bool, kWidth>& found,
             std::array<Hit, kWidth>& hits) {
    if (!walksTree()) return singleRays<AnyHit>(rays, active, t_max, found, hits);
    std::array<const Ray*, kWidth> lane_rays;
    int active_lanes = 0;
    const int stand_in = firstActive(active);
    for (int i = 0; i < kWidth; ++i) {
      // An inactive lane repeats an active ray, so that every lane holds one.
      lane_rays[i] = &rays[active[i] ? i : stand_in];
      found[i] = active[i] ? false : found[i];
      active_lanes |= active[i] << i;
    }
    if (active_lanes == 0) return;
    const RayPacket<Lanes> ray = gatherRays(lane_rays);
    std::array<bool, 3> positive;
    if (!coherent(ray, active_lanes, positive)) return singleRays<AnyHit>(rays, active, t_max, found, hits);
    const Lanes origin[3] = {ray.ox, ray.oy, ray.oz};
    const Lanes one = Lanes::broadcast(1);
    const Lanes inverse[3] = {one / ray.dx, one / ray.dy, one / ray.dz};
    Lanes t_best = Lanes::loadUnaligned(t_max.data());
    Lanes t_enter, t_exit;
    clipToSceneBox(ray, active_lanes, t_best, t_enter, t_exit);
    std::uint32_t node = 0;
    std::size_t stack_size = 0;
    const Lanes slack = Lanes::broadcast(kHitSlack);
    const Lanes relative = Lanes::broadcast(4 * std::numeric_limits<float>::epsilon());
    const Lanes sign_bit = Lanes::broadcast(-0.0f);
    // Searching clusters ray by ray, packets walk the tree's upper part
    // (only there is a leaf whose count has the cluster flag a cluster):
    // any-hit packets the single rays' nodes, groups and all, nearest-hit
    // packets the same nodes without groups.
    const unsigned cluster_width =
        AnyHit ? tree_.options.occlusion_packet_cluster_width : tree_.options.packet_cluster_width;
    const bool search_clusters = kWidth <= static_cast<int>(cluster_width);
    const KdNode* const nodes = !search_clusters ? tree_.nodes.data()
                                : AnyHit         ? tree_.cluster_nodes.data()
                                                 : tree_.nearestPacketNodes().data();
    const TriangleRun* const inner_lists = tree_.inner_lists.empty() ? nullptr : tree_.inner_lists.data();
    while (true) {
      // Lanes still looking here: a non-empty interval not beyond their hit.
      Lanes live = lessEqual(t_enter, t_exit) & lessEqual(t_enter, t_best * slack);
      bool descend = live.mask() != 0;
      while (descend && !nodes[node].isLeaf()) {
        const KdNode& n = nodes[node];
        const int axis = n.axis();
        if (inner_lists && inner_lists[node].count > 0)
          testTriangles<AnyHit>(inner_lists[node], fromCorners(ray), live, t_best, found, hits);
        const Lanes t_split = (Lanes::broadcast(n.split) - origin[axis]) * inverse[axis];
        const Lanes margin = andNot(sign_bit, t_split) * relative;
        const Lanes first_exit = min(t_exit, t_split + margin);
        const Lanes second_enter = max(t_enter, t_split - margin);
        const std::uint32_t below = node + 1, above = n.aboveChild();
        const auto [first, second] = childOrder(positive[axis], below, above);
        // Empty leaves are neither visited nor pushed.
        const bool in_first = !nodes[first].isEmptyLeaf() && (live & lessEqual(t_enter, first_exit)).mask() != 0;
        const bool in_second = !nodes[second].isEmptyLeaf() && (live & lessEqual(second_enter, t_exit)).mask() != 0;
        if (in_first && in_second) {
          stack_[stack_size++] = {second_enter, t_exit, second};
          node = first;
          t_exit = first_exit;
        } else if (in_first) {
          node = first;
          t_exit = first_exit;
        } else if (in_second) {
          node = second;
          t_enter = second_enter;
        } else {
          descend = false;
        }
        live = live & lessEqual(t_enter, t_exit) & lessEqual(t_enter, t_best * slack);
        descend = descend && live.mask() != 0;
      }
      if (descend && search_clusters && nodes[node].holdsClusters())
        searchClusters<AnyHit>(nodes[node], rays, inverse, live, t_best, found, hits);
      else if (descend)
        testLeaf<AnyHit>(nodes[node].leafTriangles(), rays, ray, live, t_best, found, hits);
      // The next waiting node with a lane that can still find a nearer hit
      // (an occluded lane's best is -infinity: it waits for nothing).
      while (true) {
        if (stack_size == 0) return;
        const PacketEntry<Lanes>& entry = stack_[--stack_size];
        const Lanes waiting = lessEqual(entry.t_enter, t_best * slack) & lessEqual(entry.t_enter, entry.t_exit);
        if (waiting.mask() == 0) continue;
        node = entry.node;
        t_enter = entry.t_enter;
        t_exit = entry.t_exit;
        break;
      }
    }
  }

  static int firstActive(const std::array<bool, kWidth>& active) {
    for (int i = 0; i < kWidth; ++i)
      if (active[i]) return i;
    return 0;
  }

  // A leaf's triangles on the live lanes. With Möller-Trumbore's test and
  // leaf blocks, where fewer rays are live than the leaf has triangles to
  // test (deep in a large tree, where the packet's rays have parted), each
  // live ray tests the blocks as a single ray does; otherwise the packet
  // tests one triangle after another, its corner and edges read from the
  // blocks. Either way a ray's answer is the single ray's, bit for bit.
  template <bool AnyHit>
  void testLeaf(TriangleRun run, const std::array<Ray, kWidth>& rays, const RayPacket<Lanes>& ray, Lanes& live,
                Lanes& t_best, std::array<bool, kWidth>& found, std::array<Hit, kWidth>& hits) {
    const auto from_corners = [&] { testTriangles<AnyHit>(run, fromCorners(ray), live, t_best, found, hits); };
    if constexpr (std::is_same_v<Test, MollerTrumboreTest>) {
      withLeafBlockLanes(
          tree_,
          [&](auto block_lanes) {
            using BlockLanes = decltype(block_lanes);
            const std::uint32_t blocks = (run.count + BlockLanes::kWidth - 1) / BlockLanes::kWidth;
            if (static_cast<std::uint32_t>(__builtin_popcount(live.mask())) * blocks < run.count)
              testBlocksPerRay<BlockLanes, AnyHit>(run, rays, live, t_best, found, hits);
            else
              testTriangles<AnyHit>(run, fromBlocks<BlockLanes>(ray), live, t_best, found, hits);
          },
          from_corners);
    } else {
      from_corners();
    }
  }

  // Each live ray through a leaf cluster or a cluster group, as a single
  // ray searches it.
  template <bool AnyHit>
  void searchClusters(const KdNode& leaf, const std::array<Ray, kWidth>& rays, const Lanes (&inverse)[3],
                      Lanes& live, Lanes& t_best, std::array<bool, kWidth>& found, std::array<Hit, kWidth>& hits) {
    alignas(32) float lane_inverse[3][kWidth];
    for (int axis = 0; axis < 3; ++axis) inverse[axis].store(lane_inverse[axis]);
    forEachLiveRay<AnyHit>(live, t_best, [&](int i, float& best) {
      return accelerator_.searchClusters<Test, AnyHit>(
          leaf, rays[i], {lane_inverse[0][i], lane_inverse[1][i], lane_inverse[2][i]}, best, found[i], hits[i],
          context_);
    });
  }

  // Each live ray against the run's blocks, as a single ray tests them.
  template <typename BlockLanes, bool AnyHit>
  void testBlocksPerRay(TriangleRun run, const std::array<Ray, kWidth>& rays, Lanes& live, Lanes& t_best,
                        std::array<bool, kWidth>& found, std::array<Hit, kWidth>& hits) {
    forEachLiveRay<AnyHit>(live, t_best, [&](int i, float& best) {
      return testLeafBlocks<BlockLanes, AnyHit>(tree_, run, MollerTrumboreTest::prepare(rays[i]), best, found[i],
                                                hits[i], context_.counter);
    });
  }

  // search(i, best) for each live ray i, best its nearest hit so far,
  // true when an any-hit query is answered: the ray is then done (its best
  // -infinity, so that no node can hold a nearer hit) and no longer live.
  template <bool AnyHit, typename Search>
  void forEachLiveRay(Lanes& live, Lanes& t_best, Search search) {
    const int live_mask = live.mask();
    alignas(32) float bests[kWidth];
    t_best.store(bests);
    for (int i = 0; i < kWidth; ++i) {
      if (!(live_mask >> i & 1)) continue;
      if (search(i, bests[i])) bests[i] = -std::numeric_limits<float>::infinity();
    }
    t_best = Lanes::load(bests);
    if (AnyHit) live = andNot(lessEqual(t_best, Lanes::broadcast(-std::numeric_limits<float>::infinity())), live);
  }

  // Tests the run's triangles on the live lanes, keeping each lane's
  // nearest hit (any-hit: marking occluded lanes done). intersect(k,
  // triangle, t_max, t, u, v) tests the triangle at position k of the
  // triangle indices.
  template <bool AnyHit, typename Intersect>
  void testTriangles(TriangleRun run, Intersect intersect, Lanes& live, Lanes& t_best, std::array<bool, kWidth>& found,
                     std::array<Hit, kWidth>& hits) {
    for (std::uint32_t k = run.first; k < run.first + run.count; ++k) {
      const std::uint32_t triangle = tree_.triangle_indices[k];
      Lanes t, u, v;
      const Lanes hit = live & intersect(k, triangle, t_best, t, u, v);
      const int mask = hit.mask();
      if (mask == 0) continue;
      if (AnyHit) {
        for (int i = 0; i < kWidth; ++i) found[i] = found[i] || (mask >> i & 1);
        // Done: no node can hold a nearer hit.
        t_best = select(hit, Lanes::broadcast(-std::numeric_limits<float>::infinity()), t_best);
        live = andNot(hit, live);
        continue;
      }
      alignas(32) float ts[kWidth], us[kWidth], vs[kWidth], bests[kWidth];
      t.store(ts);
      u.store(us);
      v.store(vs);
      t_best.store(bests);
      int replaced = 0;
      for (int i = 0; i < kWidth; ++i) {
        if (!(mask >> i & 1) || !replacesNearest(found[i], ts[i], bests[i], triangle, hits[i].triangle)) continue;
        hits[i] = {ts[i], us[i], vs[i], triangle};
        found[i] = true;
        replaced |= 1 << i;
      }
      // The new bests in registers: loading them from the scalar stores
      // above would wait for the stores to reach the cache.
      t_best = select(Lanes::fromBits(replaced), t, t_best);
    }
  }

  // The packet test of a triangle from its corners in the soup. These
  // tests are always inlined into the loop over a leaf's triangles (GCC's
  // attribute, the one a lambda takes): GCC otherwise may call them,
  // passing the lanes through memory.
  auto fromCorners(const RayPacket<Lanes>& ray) const {
    return [this, &ray](std::uint32_t, std::uint32_t triangle, Lanes t_max, Lanes& t, Lanes& u, Lanes& v)
               __attribute__((always_inline)) {
      const auto& c = soup_.corners[triangle];
      if constexpr (std::is_same_v<Test, MollerTrumboreTest>)
        return intersectMollerTrumborePacket(ray, c[0], c[1] - c[0], c[2] - c[0], t_max, t, u, v);
      else
        return intersectOptimizedPacket(ray, c[0], c[1], c[2], t_max, t, u, v);
    };
  }

  // The packet test of a leaf's triangle from its block's corner and
  // edges, so that a leaf reads its blocks, not the soup.
  template <typename BlockLanes>
  auto fromBlocks(const RayPacket<Lanes>& ray) const {
    return [&blocks = tree_.leafBlocks(BlockLanes()), &ray](std::uint32_t k, std::uint32_t, Lanes t_max, Lanes& t,
                                                            Lanes& u, Lanes& v) __attribute__((always_inline)) {
      const TriangleBlock<BlockLanes>& block = blocks[k / BlockLanes::kWidth];
      const int lane = static_cast<int>(k % BlockLanes::kWidth);
      return intersectMollerTrumborePacket(ray, block.corner(lane), block.edge1(lane), block.edge2(lane), t_max, t, u,
                                           v);
    };
  }

  const KdAccelerator& accelerator_;
  const KdTree& tree_;
  const TriangleSoup& soup_;
  QueryContext<false> context_;
  std::vector<PacketEntry<Lanes>> stack_;
};

}  // namespace kdtrace
