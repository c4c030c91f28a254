#pragma once
// Ray queries through a k-d tree, by the traversal its options name:
//  - recursive (the assignment's): a node whose box the ray misses is
//    skipped; otherwise both children are searched, below then above, and
//    then the node's own list;
//  - ordered: front to back along the ray, cutting its parameter interval
//    at each split plane (cells) or with each child's box (tight bounds),
//    with a stack of the far children; a waiting node that begins beyond
//    the nearest hit so far is skipped, so the search ends once the hit
//    lies before every node left.
// Both return exactly brute force's answer: among hits at the same t the
// triangle with the highest index wins, as in brute force's loop.

#include "accel/kd/child_order.h"
#include "accel/kd/kd_tree.h"
#include "accel/kd/leaf_block_test.h"
#include "accel/kd/leaf_cluster.h"
#include "accel/query_context.h"
#include "accel/triangle_soup.h"
#include "geometry/moller_trumbore_test.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <type_traits>

namespace kdtrace {

class KdAccelerator {
public:
  KdAccelerator(const TriangleSoup& soup, KdTree tree) : soup_(soup), tree_(std::move(tree)) {}

  const KdTree& tree() const { return tree_; }
  const TriangleSoup& soup() const { return soup_; }

  template <bool Counting>
  QueryContext<Counting> makeContext() const {
    return QueryContext<Counting>(tree_.options.usesMailbox() ? soup_.size() : 0,
                                  tree_.max_depth + 2);
  }

  template <typename Test, bool Counting>
  bool nearestHit(const Ray& ray, float t_max, Hit& nearest, QueryContext<Counting>& context) const {
    return query<Test, false>(ray, t_max, nearest, context);
  }

  template <typename Test, bool Counting>
  bool occluded(const Ray& ray, float t_max, QueryContext<Counting>& context) const {
    Hit hit;
    return query<Test, true>(ray, t_max, hit, context);
  }

  // The search of a leaf cluster or a cluster group (a leaf of the single
  // rays' nodes that holdsClusters) for a ray whose search so far found
  // `found` and the nearest hit at t_max (KdTreeOptions::
  // packet_cluster_width: a packet's rays each search the clusters it
  // reaches), given the ray's inverse direction (1 / direction, as the
  // packet's lanes hold it: its three divisions had cost the packets of
  // the 1.6 M teapot and the dragon about 1 %). True when an any-hit query
  // is answered. The mailbox starts afresh: the ray's marks from clusters
  // before are gone (the packet's other rays had it), so that a triangle
  // met in an earlier cluster is tested again, to the same t.
  template <typename Test, bool AnyHit, bool Counting>
  bool searchClusters(const KdNode& leaf, const Ray& ray, const std::array<float, 3>& inverse_direction,
                      float& t_max, bool& found, Hit& nearest, QueryContext<Counting>& context) const {
    context.mailbox.nextRay();
    Search<Test> search{Test::prepare(ray), t_max, found};
    const bool answered = visitClusters<Test, AnyHit>(leaf, AxisRay(ray, inverse_direction), search, nearest, context);
    t_max = search.t_max;
    found = search.found;
    return answered;
  }

private:
  // The ray by axis, as the cell traversal reads it: a component is then
  // one load, where Vec3's operator[] branches on the axis (a branch the
  // split axes, varying from node to node, defeat).
  struct AxisRay {
    float origin[3];
    // For the split planes' t: a product instead of a division.
    float inverse_direction[3];
    // Where the ray crosses a split plane from above to below: the
    // direction's sign bit set, -0 included (its infinite inverse is
    // negative too).
    bool above_first[3];

    AxisRay() = default;  // for tight boxes, whose traversal reads none of it
    explicit AxisRay(const Ray& ray)
        : AxisRay(ray, {1 / ray.direction.x, 1 / ray.direction.y, 1 / ray.direction.z}) {}
    // With the inverse direction already worked out (a packet's lanes hold
    // it, by the same division).
    AxisRay(const Ray& ray, const std::array<float, 3>& inverse) {
      for (int axis = 0; axis < 3; ++axis) {
        origin[axis] = ray.origin[axis];
        inverse_direction[axis] = inverse[axis];
        above_first[axis] = std::signbit(ray.direction[axis]);
      }
    }
  };

  // The search state of one ray.
  template <typename Test>
  struct Search {
    typename Test::Prepared prepared;
    float t_max;   // the nearest hit so far, or the ray's end
    bool found = false;
  };

  // Always inlined, as the walk below: called, the two cost single rays
  // 2 to 4 % (most rays are cheap: half the bench's primary rays miss the
  // scene's box).
  template <typename Test, bool AnyHit, bool Counting>
  [[gnu::always_inline]] bool query(const Ray& ray, float t_max, Hit& nearest, QueryContext<Counting>& context) const {
    if (tree_.nodes.empty()) return false;
    context.mailbox.nextRay();
    Search<Test> search{Test::prepare(ray), t_max};
    if (tree_.options.traversal == Traversal::recursive) {
      visitRecursively<Test, AnyHit>(0, ray, search, nearest, context);
    } else if (!startsInLastHitCell(ray, context) ||
               !searchFromLastHit<Test, AnyHit>(ray, search, nearest, context)) {
      visitInOrder<Test, AnyHit>(ray, search, nearest, context);
    }
    return search.found;
  }

  // Tests the node's own triangles; true when an any-hit query is answered.
  template <typename Test, bool AnyHit, bool Counting>
  bool testTriangles(TriangleRun run, Search<Test>& search, Hit& nearest, QueryContext<Counting>& context) const {
    const bool mailbox = tree_.options.usesMailbox();
    for (std::uint32_t i = run.first; i < run.first + run.count; ++i) {
      std::uint32_t triangle = tree_.triangle_indices[i];
      if (mailbox && !context.mailbox.firstVisit(triangle)) continue;
      context.counter.test();
      const auto& c = soup_.corners[triangle];
      Hit hit;
      if (!Test::intersect(search.prepared, c[0], c[1], c[2], search.t_max, hit)) continue;
      context.counter.found();
      if (AnyHit) {
        search.found = true;
        return true;
      }
      if (!replacesNearest(search.found, hit.t, search.t_max, triangle, nearest.triangle)) continue;
      nearest = hit;
      nearest.triangle = triangle;
      search.t_max = hit.t;
      search.found = true;
    }
    return false;
  }

  // A leaf's triangles: by blocks where the tree has them and the test is
  // theirs (leaf_block_test.h), otherwise one by one. A repeated triangle
  // (straddlers lie in several leaves) is tested again rather than looked
  // up in the mailbox: a test of a block costs less.
  template <typename Test, bool AnyHit, bool Counting>
  bool testLeaf(TriangleRun run, Search<Test>& search, Hit& nearest, QueryContext<Counting>& context) const {
    const auto one_by_one = [&] { return testTriangles<Test, AnyHit>(run, search, nearest, context); };
    if constexpr (std::is_same_v<Test, MollerTrumboreTest>) {
      return withLeafBlockLanes(
          tree_,
          [&](auto lanes) {
            return testLeafBlocks<decltype(lanes), AnyHit>(tree_, run, search.prepared, search.t_max, search.found,
                                                           nearest, context.counter);
          },
          one_by_one);
    } else {
      return one_by_one();
    }
  }

  // The assignment's search. Box tests ignore the nearest hit so far, as the
  // course's do, so that both count the same intersection tests.
  template <typename Test, bool AnyHit, bool Counting>
  bool visitRecursively(std::uint32_t index, const Ray& ray, Search<Test>& search, Hit& nearest,
                        QueryContext<Counting>& context) const {
    float t_enter, t_exit;
    if (!tree_.boxes[index].intersect(ray, std::numeric_limits<float>::infinity(), t_enter, t_exit))
      return false;
    const KdNode& node = tree_.nodes[index];
    if (node.isLeaf()) {
      context.counter.leaf();
    } else {
      context.counter.step();
      if (visitRecursively<Test, AnyHit>(index + 1, ray, search, nearest, context) ||
          visitRecursively<Test, AnyHit>(node.aboveChild(), ray, search, nearest, context))
        return true;
    }
    if (node.isLeaf()) return testLeaf<Test, AnyHit>(node.leafTriangles(), search, nearest, context);
    return testTriangles<Test, AnyHit>(tree_.ownTriangles(index), search, nearest, context);
  }

  // Chooses the loop for the tree: tight boxes or cells, inner lists or
  // none, each compiled apart so that the loop tests neither per step.
  template <typename Test, bool AnyHit, bool Counting>
  void visitInOrder(const Ray& ray, Search<Test>& search, Hit& nearest,
                    QueryContext<Counting>& context) const {
    const bool tight = tree_.options.bounds == ChildBounds::tight;
    if (!tree_.inner_lists.empty())
      return tight ? visitBoxesOrCellsInOrder<Test, AnyHit, true, true>(ray, search, nearest, context)
                   : visitBoxesOrCellsInOrder<Test, AnyHit, false, true>(ray, search, nearest, context);
    return tight ? visitBoxesOrCellsInOrder<Test, AnyHit, true, false>(ray, search, nearest, context)
                 : visitBoxesOrCellsInOrder<Test, AnyHit, false, false>(ray, search, nearest, context);
  }

  template <typename Test, bool AnyHit, bool Tight, bool InnerLists, bool Counting>
  void visitBoxesOrCellsInOrder(const Ray& ray, Search<Test>& search, Hit& nearest,
                                QueryContext<Counting>& context) const {
    float t_enter, t_exit;
    if (!tree_.boxes[0].intersect(ray, search.t_max, t_enter, t_exit)) return;
    if (t_enter > 0 && tree_.diagonal_slabs.missedBy(ray, t_enter, t_exit)) return;
    // Its three divisions after the scene box's test, which half of the
    // benchmark's primary rays fail.
    const AxisRay axis_ray = Tight ? AxisRay() : AxisRay(ray);
    walkInOrder<Test, AnyHit, Tight, InnerLists>({0, t_enter, t_exit}, ray, axis_ray, search, nearest, context);
  }

  // The ordered traversal of the subtree at current.node over the ray's
  // interval there. True when an any-hit query is answered. With leaf
  // clusters, the single rays' node (a cluster or a leaf) where a nearest
  // hit is found becomes the context's last_hit_node. current is a copy,
  // not clipped in place: the out-of-line box test would take its address,
  // and it would then live in memory, not in registers.
  template <typename Test, bool AnyHit, bool Tight, bool InnerLists, bool Counting>
  [[gnu::always_inline]] bool walkInOrder(TraversalEntry current, const Ray& ray, const AxisRay& axis_ray,
                                          Search<Test>& search, Hit& nearest, QueryContext<Counting>& context) const {
    TraversalEntry* const stack = context.stack.data();
    // With leaf clusters single rays search the tree down to them (only
    // there is a leaf whose count has the cluster flag a cluster).
    const bool clustered = !tree_.cluster_nodes.empty();
    const KdNode* const nodes = clustered ? tree_.cluster_nodes.data() : tree_.nodes.data();
    std::size_t stack_size = 0;
    while (true) {
      // Down to a leaf, pushing the far children the ray also crosses.
      bool reached_leaf = true;
      while (!nodes[current.node].isLeaf()) {
        const KdNode& node = nodes[current.node];
        // The above child lies far away in memory: fetch it while the
        // split is weighed.
        __builtin_prefetch(&nodes[node.aboveChild()]);
        context.counter.step();
        if constexpr (InnerLists) {
          const TriangleRun run = tree_.inner_lists[current.node];
          if (run.count > 0 && testTriangles<Test, AnyHit>(run, search, nearest, context)) return true;
        }
        TraversalEntry far;
        int next = Tight ? chooseByBoxes(node, current, ray, search.t_max, far)
                         : chooseBySplit(node, current, axis_ray, far);
        // Empty leaves, which the SAH makes to cut off empty space, are
        // neither visited nor pushed.
        if (next == 2 && nodes[far.node].isEmptyLeaf()) next = 1;
        if (next >= 1 && nodes[current.node].isEmptyLeaf()) {
          // On to the far child, unless it begins beyond the nearest hit.
          const bool far_waits = next == 2 && !(far.t_enter > search.t_max * kHitSlack);
          if (far_waits) current = far;
          next = far_waits ? 1 : 0;
        }
        if (next == 2) stack[stack_size++] = far;
        if (next == 0) {
          reached_leaf = false;
          break;
        }
      }
      if (reached_leaf) {
        const KdNode& leaf = nodes[current.node];
        const float t_before = search.t_max;
        if (!Tight && clustered && leaf.holdsClusters()) {
          if (visitClusters<Test, AnyHit>(leaf, axis_ray, search, nearest, context)) return true;
        } else if (!leaf.isEmptyLeaf()) {
          // (An empty leaf is reached only where a walk begins: the scene's
          // root, or a cell a rope leads to.)
          context.counter.leaf();
          if (testLeaf<Test, AnyHit>(leaf.leafTriangles(), search, nearest, context)) return true;
        }
        if (!AnyHit && clustered && search.t_max != t_before) context.last_hit_node = current.node;
      }
      // The next waiting node that can still hold a nearer hit. Nodes on
      // the stack mostly come front to back, but not always (a ray in a
      // split plane visits both sides over the same interval), so each one
      // is checked rather than the first too far ending the search.
      do {
        if (stack_size == 0) return false;
        current = stack[--stack_size];
      } while (current.t_enter > search.t_max * kHitSlack);
    }
  }

  // With ropes (cluster_ropes.h), for a ray that startsInLastHitCell: the
  // search from that cell, each cell along the ray with the ordered
  // traversal over the ray's interval in it, then the node beyond the face
  // it leaves by, until a cell begins beyond the nearest hit or the ray
  // leaves the scene. Each cell left counts as a step. False, having
  // searched nothing, for a ray with a direction component zero or too
  // small to invert, which may run in a face's plane, whose two sides the
  // traversal from the root searches both of (and false after a cycle,
  // below).
  template <typename Test, bool AnyHit, bool Counting>
  bool searchFromLastHit(const Ray& ray, Search<Test>& search, Hit& nearest, QueryContext<Counting>& context) const {
    std::uint32_t node = context.last_hit_node;
    const AxisRay axis_ray(ray);
    for (float inverse : axis_ray.inverse_direction)
      if (!(std::abs(inverse) < std::numeric_limits<float>::infinity())) return false;
    float t_enter = 0;
    // A ray meets each cell once at most, so more moves than nodes could
    // only come of a cycle through cells of no width; the search from the
    // root then finishes the query.
    for (std::size_t moves = 0; moves < tree_.cluster_nodes.size(); ++moves) {
      context.counter.step();
      std::uint32_t beyond;
      const float t_exit = exitFromCell(tree_.cluster_ropes[node], axis_ray, beyond);
      const TraversalEntry cell{node, t_enter, std::min(t_exit * kSlabSlack, search.t_max)};
      if (walkInOrder<Test, AnyHit, false, false>(cell, ray, axis_ray, search, nearest, context)) return true;
      if (beyond == NodeRopes::kNone || t_exit > search.t_max * kHitSlack) return true;
      node = beyond;
      t_enter = t_exit;
    }
    return false;
  }

  // Whether the ray's origin lies inside the cell of the context's
  // last_hit_node (strictly: a ray starting on a face may meet triangles
  // lying in it across the face), where trees with ropes search from.
  template <bool Counting>
  bool startsInLastHitCell(const Ray& ray, const QueryContext<Counting>& context) const {
    const std::uint32_t node = context.last_hit_node;
    return node < tree_.cluster_ropes.size() && tree_.cluster_ropes[node].cell.holdsStrictly(ray.origin);
  }

  // Where the ray leaves the cell (by the first of its far sides), and the
  // node beyond that face. Each far face's rope is read beside its t, so
  // that the next cell's index is chosen with the t rather than loaded
  // after the comparisons have found the axis.
  static float exitFromCell(const NodeRopes& ropes, const AxisRay& ray, std::uint32_t& beyond) {
    float t_exit = std::numeric_limits<float>::infinity();
    // The x face's where no t lies below infinity.
    beyond = ropes.beyond[0][ray.above_first[0] ? 0 : 1];
    for (int axis = 0; axis < 3; ++axis) {
      const float far = ray.above_first[axis] ? ropes.cell.lo[axis] : ropes.cell.hi[axis];
      const float t = (far - ray.origin[axis]) * ray.inverse_direction[axis];
      const std::uint32_t next = ropes.beyond[axis][ray.above_first[axis] ? 0 : 1];
      if (t < t_exit) {
        t_exit = t;
        beyond = next;
      }
    }
    return t_exit;
  }

  // A leaf cluster or a cluster group. True when an any-hit query is
  // answered.
  template <typename Test, bool AnyHit, bool Counting>
  bool visitClusters(const KdNode& leaf, const AxisRay& axis_ray, Search<Test>& search, Hit& nearest,
                     QueryContext<Counting>& context) const {
    const ClusterRay ray(axis_ray.origin, axis_ray.inverse_direction, axis_ray.above_first);
    if (leaf.isClusterGroup()) return visitClusterGroup<Test, AnyHit>(leaf.clusterGroup(), ray, search, nearest, context);
    return visitCluster<Test, AnyHit>(leaf.cluster(), ray, search, nearest, context);
  }

  // A cluster group: its clusters whose boxes the ray meets, nearest first
  // (visitBoxes). A cluster's box bounds its leaves' boxes, and the slab
  // test's roundings keep the order: a ray meeting a leaf's box meets its
  // cluster's, entering it no later.
  template <typename Test, bool AnyHit, bool Counting>
  bool visitClusterGroup(ClusterGroupRun group, const ClusterRay& ray, Search<Test>& search, Hit& nearest,
                         QueryContext<Counting>& context) const {
    return visitBoxes<AnyHit>(tree_.cluster_groups.data() + group.first_block, group.clusters, ray, search.t_max,
                              context.counter, [&](LeafClusterRun cluster) {
                                return visitCluster<Test, AnyHit>(cluster, ray, search, nearest, context);
                              });
  }

  // A leaf cluster: its leaves whose boxes the ray meets, nearest first
  // (visitBoxes).
  template <typename Test, bool AnyHit, bool Counting>
  bool visitCluster(LeafClusterRun cluster, const ClusterRay& ray, Search<Test>& search, Hit& nearest,
                    QueryContext<Counting>& context) const {
    return visitBoxes<AnyHit>(tree_.cluster_blocks.data() + cluster.first_block, cluster.leaves, ray, search.t_max,
                              context.counter, [&](TriangleRun run) {
                                context.counter.leaf();
                                return testLeaf<Test, AnyHit>(run, search, nearest, context);
                              });
  }

  // The first count boxes (at most 32) of blocks from `blocks` on that the
  // ray meets, nearest first, each box's run given to visit, until the
  // next begins beyond the nearest hit so far, t_max (a hit found in one
  // box can lie beyond a later one's entry, so each is checked). An
  // any-hit query takes the boxes in their order: it ends at any hit, and
  // its t_max never shrinks, so that neither the order nor the check of
  // each entry could spare it a box. Each block tested counts as a step.
  // True when visit answers an any-hit query.
  template <bool AnyHit, typename Block, typename Counter, typename Visit>
  [[gnu::always_inline]] static bool visitBoxes(const Block* blocks, std::uint32_t count, const ClusterRay& ray,
                                                const float& t_max, Counter& counter, Visit&& visit) {
    constexpr std::uint32_t kWidth = Block::kWidth;
    const Lanes8 t_limit = Lanes8::broadcast(t_max * kClusterSlack);
    alignas(32) float t_enter[32];
    std::uint32_t met = 0;
    for (std::uint32_t b = 0; b * kWidth < count; ++b) {
      counter.boxBlock();
      Lanes8 t;
      met |= static_cast<std::uint32_t>(blocks[b].intersect(ray, t_limit, t)) << (kWidth * b);
      if (!AnyHit) t.store(t_enter + kWidth * b);
    }
    if (count < 32) met &= (1u << count) - 1;
    while (met != 0) {
      const std::uint32_t k = AnyHit ? static_cast<std::uint32_t>(__builtin_ctz(met)) : firstEntered(met, t_enter);
      if (!AnyHit && t_enter[k] > t_max * kClusterSlack) return false;
      met &= ~(1u << k);
      if (visit(blocks[k / kWidth].runs[k % kWidth])) return true;
    }
    return false;
  }

  // Cells: the split plane cuts the ray's interval. Returns how many
  // children to visit (0, 1, or 2 with far to be pushed) and moves current
  // to the first of them. Crossing the plane, the ray meets the child its
  // direction comes from first: below for a direction component with a
  // clear sign bit, above for one with the bit set. A plane beyond the
  // interval leaves the ray in that first child, a plane before it (or
  // behind the origin) in the second; within a relative slack of the
  // interval's ends both are visited, so that rounding never skips a cell
  // the ray touches. A ray starting in the plane, its interval from 0,
  // visits both, so that a triangle lying in the plane (stored on one
  // side) is tested for its hit at t = 0. A zero direction component gives
  // an infinite t_split, signed so that the ray stays in the child it
  // starts in, or, for a ray running in the plane, NaN: neither test holds,
  // and both children are visited over the whole interval (the clamps
  // below take NaN to the interval's ends). Always inlined: called as a
  // function, current and far would live in memory.
  [[gnu::always_inline]] int chooseBySplit(const KdNode& node, TraversalEntry& current, const AxisRay& ray,
                                           TraversalEntry& far) const {
    const int axis = node.axis();
    const float t_split = (node.split - ray.origin[axis]) * ray.inverse_direction[axis];
    const std::uint32_t below = current.node + 1, above = node.aboveChild();
    const auto [first, second] = childOrder(!ray.above_first[axis], below, above);
    if (t_split > current.t_exit * kSlabSlack) {
      current.node = first;
      return 1;
    }
    if (t_split * kSlabSlack < current.t_enter) {
      current.node = second;
      return 1;
    }
    far = {second, std::max(current.t_enter, std::min(t_split, current.t_exit)), current.t_exit};
    current = {first, current.t_enter, std::min(current.t_exit, std::max(t_split, current.t_enter))};
    return 2;
  }

  // Tight boxes: each child's own box cuts the ray's interval.
  int chooseByBoxes(const KdNode& node, TraversalEntry& current, const Ray& ray, float t_max,
                    TraversalEntry& far) const {
    const auto [first, second] = childOrder(ray.direction[node.axis()] >= 0, current.node + 1, node.aboveChild());
    TraversalEntry a{first, 0, 0}, b{second, 0, 0};
    const float t_end = std::min(t_max * kHitSlack, current.t_exit);
    bool hit_a = clipToBox(a, ray, current.t_enter, t_end);
    bool hit_b = clipToBox(b, ray, current.t_enter, t_end);
    if (hit_a && hit_b) {
      far = b;
      current = a;
      return 2;
    }
    if (!hit_a && !hit_b) return 0;
    current = hit_a ? a : b;
    return 1;
  }

  bool clipToBox(TraversalEntry& entry, const Ray& ray, float t_enter, float t_exit) const {
    const Bounds3& box = tree_.boxes[entry.node];
    if (box.isEmpty() || !box.intersect(ray, t_exit, entry.t_enter, entry.t_exit)) return false;
    entry.t_enter = std::max(entry.t_enter, t_enter);
    return entry.t_enter <= entry.t_exit;
  }

  const TriangleSoup& soup_;
  KdTree tree_;
};

}  // namespace kdtrace
