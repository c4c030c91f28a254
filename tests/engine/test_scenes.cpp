#include "engine/test_scenes.h"

#include "scene/teapot.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace kdtrace::testing {

std::vector<KdTreeOptions> allKdVariants() {
  std::vector<KdTreeOptions> variants;
  for (SplitMethod split : {SplitMethod::middle, SplitMethod::sah})
    for (StraddlePolicy straddle : {StraddlePolicy::node, StraddlePolicy::both, StraddlePolicy::clip})
      for (ChildBounds bounds : {ChildBounds::cell, ChildBounds::tight})
        for (Traversal traversal : {Traversal::recursive, Traversal::ordered}) {
          KdTreeOptions options;
          options.split = split;
          options.straddle = straddle;
          options.bounds = bounds;
          options.traversal = traversal;
          options.leaf_size = split == SplitMethod::sah ? 1 : 16;
          variants.push_back(options);
        }
  // The fast preset, whose SAH refines beyond the greedy cost, with cell
  // and with tight bounds.
  for (ChildBounds bounds : {ChildBounds::cell, ChildBounds::tight}) {
    KdTreeOptions options = fastOptions();
    options.bounds = bounds;
    variants.push_back(options);
  }
  // Leaves as blocks of eight under the bench's quickest tree (unbinned,
  // and as it is for large scenes: a block's test at half a step), of four
  // under the assignment's tree searched in order (with its inner lists),
  // of eight under the assignment's tree as it is (recursive).
  KdTreeOptions quickest = quickestOptions(0);
  quickest.binned_above = 0;
  variants.push_back(quickest);
  variants.push_back(quickestOptions(kQuickestLargeScene));
  KdTreeOptions classic = classicOptions();
  classic.traversal = Traversal::ordered;
  classic.leaf_block_width = 4;
  variants.push_back(classic);
  KdTreeOptions recursive = classicOptions();
  recursive.leaf_block_width = 8;
  variants.push_back(recursive);
  // The upper levels binned (nodes of 64 triangles or more): under the
  // bench's tree, and with straddlers kept in their nodes, tight bounds,
  // searched recursively.
  KdTreeOptions binned = quickest;
  binned.binned_above = 64;
  variants.push_back(binned);
  KdTreeOptions binned_node = *std::find_if(variants.begin(), variants.end(), [](const KdTreeOptions& o) {
    return o.split == SplitMethod::sah && o.straddle == StraddlePolicy::node && o.bounds == ChildBounds::tight &&
           o.traversal == Traversal::recursive;
  });
  binned_node.binned_above = 64;
  variants.push_back(binned_node);
  // Leaf clusters (the bench's trees above have them, of up to 32 leaves,
  // with ropes): of one (a subtree cutting off empty space around one
  // leaf) under fast (no blocks, no ropes), of eight with ropes under the
  // SAH with straddlers in both children (the mailbox) and under the
  // middle split.
  KdTreeOptions single_leaf_clusters = fastOptions();
  single_leaf_clusters.leaf_cluster_size = 1;
  variants.push_back(single_leaf_clusters);
  for (SplitMethod split : {SplitMethod::sah, SplitMethod::middle}) {
    KdTreeOptions options = *std::find_if(variants.begin(), variants.end(), [split](const KdTreeOptions& o) {
      return o.split == split && o.straddle == (split == SplitMethod::sah ? StraddlePolicy::both : StraddlePolicy::clip) &&
             o.bounds == ChildBounds::cell && o.traversal == Traversal::ordered;
    });
    options.leaf_cluster_size = 8;
    options.cluster_ropes = true;
    variants.push_back(options);
  }
  // Packets searching the clusters ray by ray: of eight (and four) under
  // the bench's tree for the largest scenes; with clusters of one and
  // ropes, nearest-hit packets of four (not eight) and any-hit packets
  // walking the subtrees.
  variants.push_back(quickestOptions(kQuickestClusterPackets8));
  single_leaf_clusters.packet_cluster_width = 4;
  single_leaf_clusters.cluster_ropes = true;
  variants.push_back(single_leaf_clusters);
  // Cluster groups of two, over those clusters of one leaf with ropes and
  // packets of four searching them, any-hit packets the groups too.
  single_leaf_clusters.cluster_group_size = 2;
  single_leaf_clusters.occlusion_packet_cluster_width = 4;
  variants.push_back(single_leaf_clusters);
  // The face diagonals' slabs (the bench's trees above have them, over
  // cells) over tight boxes, under fast.
  KdTreeOptions tight_slabs = fastOptions();
  tight_slabs.bounds = ChildBounds::tight;
  tight_slabs.diagonal_slabs = true;
  variants.push_back(tight_slabs);
  // The shadow rays' origins weighed heavily in the SAH, with the
  // straddlers left in their nodes (whose cost the weight leaves alone).
  KdTreeOptions origin_weighted = fastOptions();
  origin_weighted.straddle = StraddlePolicy::node;
  origin_weighted.origin_weight = 2;
  variants.push_back(origin_weighted);
  return variants;
}

std::string describe(const KdTreeOptions& o) {
  std::string name = toString(o.split) + "/" + toString(o.straddle) + "/" + toString(o.bounds) + "/" + toString(o.traversal);
  if (o.termination_factor != 1) name += "/termination " + std::to_string(o.termination_factor);
  if (o.origin_weight != 0) name += "/origin weight " + std::to_string(o.origin_weight);
  if (o.leaf_block_width > 0) name += "/leaf blocks of " + std::to_string(o.leaf_block_width);
  if (o.binned_above > 0) name += "/binned above " + std::to_string(o.binned_above);
  if (o.leaf_cluster_size > 0) name += "/leaf clusters of " + std::to_string(o.leaf_cluster_size);
  if (o.cluster_group_size > 0) name += "/cluster groups of " + std::to_string(o.cluster_group_size);
  if (o.packet_cluster_width > 0) name += "/packets of " + std::to_string(o.packet_cluster_width) + " search clusters";
  if (o.occlusion_packet_cluster_width > 0)
    name += "/any-hit packets of " + std::to_string(o.occlusion_packet_cluster_width) + " search clusters";
  if (o.cluster_ropes) name += "/ropes";
  if (o.diagonal_slabs) name += "/diagonal slabs";
  return name;
}

Bounds3 finiteBox(const TriangleSoup& soup) {
  Bounds3 box;
  for (std::size_t i = 0; i < soup.size(); ++i)
    if (!soup.isNonFinite(i)) box.extend(soup.bounds(i));
  return box;
}

Vec3 randomPoint(std::mt19937& random, const Bounds3& box) {
  Vec3 p;
  for (int axis = 0; axis < 3; ++axis)
    p[axis] = std::uniform_real_distribution<float>(box.lo[axis], box.hi[axis])(random);
  return p;
}

Vec3 randomDirection(std::mt19937& random) {
  std::normal_distribution<float> normal;
  Vec3 d(normal(random), normal(random), normal(random));
  return dot(d, d) > 0 ? normalize(d) : Vec3(1, 0, 0);
}

namespace {

TriangleSoup randomSoup(std::mt19937& random, std::size_t count, const Bounds3& box, float size) {
  TriangleSoup soup;
  for (std::size_t i = 0; i < count; ++i) {
    Vec3 a = randomPoint(random, box);
    soup.corners.push_back({a, a + randomDirection(random) * size, a + randomDirection(random) * size});
  }
  return soup;
}

// Walls of a room: axis-aligned squares of two triangles each, on planes
// where the SAH splits, and small triangles strewn between them.
TriangleSoup room(std::mt19937& random) {
  TriangleSoup soup;
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    for (float wall : {0.0f, 4.0f, 10.0f})
      for (int i = 0; i < 10; ++i)
        for (int j = 0; j < 10; ++j) {
          Vec3 a;
          a[axis] = wall, a[u] = static_cast<float>(i), a[v] = static_cast<float>(j);
          Vec3 b = a, d = a;
          b[u] += 1;
          d[v] += 1;
          const Vec3 c = b + (d - a);
          soup.corners.push_back({a, b, c});
          soup.corners.push_back({a, c, d});
        }
  }
  TriangleSoup clutter = randomSoup(random, 500, Bounds3(Vec3(0, 0, 0), Vec3(10, 10, 10)), 0.5f);
  soup.corners.insert(soup.corners.end(), clutter.corners.begin(), clutter.corners.end());
  return soup;
}

}  // namespace

std::vector<NamedScene> differentialScenes() {
  std::mt19937 random(42);
  std::vector<NamedScene> scenes;
  scenes.push_back({"teapot", TriangleSoup(makeTeapot(10))});
  scenes.push_back({"random soup", randomSoup(random, 3000, Bounds3(Vec3(-10, -10, -10), Vec3(10, 10, 10)), 2)});

  TriangleSoup flat;
  for (int i = 0; i < 2000; ++i) {
    Vec3 a = randomPoint(random, Bounds3(Vec3(-10, 0, -10), Vec3(10, 0, 10)));
    Vec3 b = a + Vec3(std::uniform_real_distribution<float>(-1, 1)(random), 0, 0.5f);
    Vec3 c = a + Vec3(0.3f, 0, std::uniform_real_distribution<float>(-1, 1)(random));
    flat.corners.push_back({a, b, c});
  }
  scenes.push_back({"flat", flat});

  TriangleSoup identical;
  for (int i = 0; i < 500; ++i) identical.corners.push_back({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0.5f)});
  for (int i = 0; i < 100; ++i) identical.corners.push_back({Vec3(2, 2, 2), Vec3(2, 2, 2), Vec3(2, 2, 2)});
  scenes.push_back({"identical", identical});

  scenes.push_back({"around 1e6", randomSoup(random, 2000, Bounds3(Vec3(1e6f, -1e6f, 1e6f), Vec3(1e6f + 2000, -1e6f + 2000, 1e6f + 2000)), 100)});

  TriangleSoup degenerate = randomSoup(random, 1500, Bounds3(Vec3(-5, -5, -5), Vec3(5, 5, 5)), 1);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  for (int i = 0; i < 200; ++i) {
    Vec3 a = randomPoint(random, Bounds3(Vec3(-5, -5, -5), Vec3(5, 5, 5)));
    degenerate.corners.push_back({a, a + Vec3(1, 1, 1), a + Vec3(2, 2, 2)});  // a line
    degenerate.corners.push_back({a, a, a + Vec3(0, 1, 0)});                    // two equal corners
    if (i % 10 == 0) degenerate.corners.push_back({a, Vec3(nan, 0, 0), a + Vec3(1, 0, 0)});
    if (i % 10 == 5) degenerate.corners.push_back({a, Vec3(inf, 0, 0), a + Vec3(0, 0, 1)});
  }
  scenes.push_back({"degenerate", degenerate});
  scenes.push_back({"room", room(random)});
  return scenes;
}

std::vector<Ray> differentialRays(const TriangleSoup& soup, std::size_t count, unsigned seed) {
  std::mt19937 random(seed);
  const Bounds3 box = finiteBox(soup);
  const Vec3 margin = box.extent() * 0.5f + Vec3(1, 1, 1);
  const Bounds3 around(box.lo - margin, box.hi + margin);
  std::vector<Ray> rays;
  for (std::size_t i = 0; i < count; ++i) {
    Ray ray;
    const Vec3 target = randomPoint(random, box);
    switch (i % 4) {
      case 0:  // from outside, aimed at a point of the box
        ray.origin = randomPoint(random, around);
        ray.direction = target - ray.origin;
        break;
      case 1:  // from inside
        ray.origin = target;
        ray.direction = randomDirection(random);
        break;
      case 2: {  // from a plane through a triangle corner, where splits lie
        const auto& corners = soup.corners[random() % soup.size()];
        ray.origin = randomPoint(random, around);
        int axis = static_cast<int>(random() % 3);
        ray.origin[axis] = corners[random() % 3][axis];
        ray.direction = randomDirection(random);
        if (random() % 2) ray.direction[axis] = 0;  // along that plane
        break;
      }
      default: {  // zero components: axis-parallel rays and rays in axis planes
        ray.origin = randomPoint(random, around);
        ray.direction = target - ray.origin;
        int zeros = 1 + static_cast<int>(random() % 2);
        for (int k = 0; k < zeros; ++k) ray.direction[(i / 4 + k) % 3] = 0;
        if (dot(ray.direction, ray.direction) == 0) ray.direction = Vec3(0, 0, 1);
      }
    }
    rays.push_back(ray);
  }
  return rays;
}

}  // namespace kdtrace::testing
