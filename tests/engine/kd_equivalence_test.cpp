// Every k-d tree variant returns exactly brute force's answers: the same
// nearest triangle at the same t (bit for bit: the engine is built without
// fused multiply-adds, so every path computes a test identically), the same
// any-hit answers, on the teapot and on degenerate scenes, for rays from
// outside, from inside, from split planes and with zero direction
// components: 38 variants (24 combinations, the fast preset with either
// bounds, trees with leaf blocks, with binned upper levels, with leaf
// clusters and with the face diagonals' slabs) x 4 tests x 7 scenes x
// 3,000 rays, 3.2 million queries of each kind. With Möller-Trumbore's test the leaf blocks are tested a block at a
// time, with the others one by one.

#include "accel/brute_force.h"
#include "accel/kd/kd_accelerator.h"
#include "accel/kd/kd_builder.h"
#include "engine/test_scenes.h"
#include "geometry/triangle_tests.h"
#include "scene/teapot.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <sstream>

namespace kdtrace::testing {
namespace {

// Brute force's answers for a ray set, computed once per scene and test.
struct Reference {
  std::vector<bool> hit;
  std::vector<Hit> nearest;
  std::vector<float> shadow_t_max;  // an any-hit query per ray, ending here
  std::vector<bool> occluded;
};

template <typename Test>
Reference referenceAnswers(const TriangleSoup& soup, const std::vector<Ray>& rays) {
  BruteForce brute(soup);
  auto context = brute.makeContext<false>();
  Reference r;
  const float infinity = std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < rays.size(); ++i) {
    Hit hit;
    r.hit.push_back(brute.nearestHit<Test>(rays[i], infinity, hit, context));
    r.nearest.push_back(hit);
    // Half the any-hit queries end just before the nearest hit (must miss
    // it), the others just after it or at infinity.
    float t_max = r.hit.back() ? (i % 2 ? hit.t * 0.999f : hit.t * 1.001f) : (i % 2 ? 1.0f : infinity);
    r.shadow_t_max.push_back(t_max);
    r.occluded.push_back(brute.occluded<Test>(rays[i], t_max, context));
  }
  return r;
}

template <typename Test>
void expectSameAnswers(const NamedScene& scene, const std::vector<Ray>& rays, const Reference& reference) {
  for (const KdTreeOptions& options : allKdVariants()) {
    KdAccelerator tree(scene.soup, buildKdTree(scene.soup, options));
    auto context = tree.makeContext<false>();
    int mismatches = 0;
    for (std::size_t i = 0; i < rays.size() && mismatches < 5; ++i) {
      Hit hit;
      bool found = tree.nearestHit<Test>(rays[i], std::numeric_limits<float>::infinity(), hit, context);
      bool occluded = tree.occluded<Test>(rays[i], reference.shadow_t_max[i], context);
      bool same = found == reference.hit[i] && occluded == reference.occluded[i] &&
                  (!found || (hit.triangle == reference.nearest[i].triangle && hit.t == reference.nearest[i].t));
      if (!same) {
        ++mismatches;
        ADD_FAILURE() << scene.name << ", " << describe(options) << ", ray " << i << ": tree "
                      << found << " triangle " << hit.triangle << " t " << hit.t << " occluded " << occluded
                      << "; brute force " << reference.hit[i] << " triangle " << reference.nearest[i].triangle
                      << " t " << reference.nearest[i].t << " occluded " << reference.occluded[i];
      }
    }
  }
}

class KdEquivalence : public ::testing::TestWithParam<TriangleTestKind> {};

TEST_P(KdEquivalence, EveryVariantAnswersAsBruteForce) {
  static const std::vector<NamedScene> scenes = differentialScenes();
  for (const NamedScene& scene : scenes) {
    std::vector<Ray> rays = differentialRays(scene.soup, 3000, 7);
    withTriangleTest(GetParam(), [&](auto test) {
      using Test = decltype(test);
      expectSameAnswers<Test>(scene, rays, referenceAnswers<Test>(scene.soup, rays));
    });
  }
}

// 4,000 rays from around the object, aimed into it, through every variant
// with the optimised and the Möller-Trumbore test.
void expectSameAnswersOnRaysInto(const Bounds3& object, const NamedScene& scene) {
  std::mt19937 random(3);
  const Vec3 margin = object.extent();
  const Bounds3 around(object.lo - margin, object.hi + margin);
  std::vector<Ray> rays;
  for (int i = 0; i < 4000; ++i) {
    const Vec3 origin = randomPoint(random, around);
    rays.push_back({origin, randomPoint(random, object) - origin});
  }
  for (TriangleTestKind kind : {TriangleTestKind::optimized, TriangleTestKind::moller_trumbore}) {
    withTriangleTest(kind, [&](auto test) {
      using Test = decltype(test);
      expectSameAnswers<Test>(scene, rays, referenceAnswers<Test>(scene.soup, rays));
    });
  }
}

// A small object on a floor some 10^5 times its size, the floor's two
// triangles tilted through the object's finely split cells: clipping them
// to such a cell rounds by the floor's magnitude, not the cell's, and a
// part rounded too small would lose the floor from a cell the ray crosses
// it in.
TEST(KdEquivalenceOnAFloor, EveryVariantFindsALargeFloorThroughSmallCells) {
  NamedScene scene{"teapot on a floor", TriangleSoup(makeTeapot(10))};
  const Bounds3 object = finiteBox(scene.soup);
  const Vec3 centre = (object.lo + object.hi) * 0.5f;
  const float half = 1e6f;
  const auto floor = [&](float x, float y) { return Vec3(x, y, centre.z + 0.31f * (x - centre.x) + 0.17f * (y - centre.y)); };
  const Vec3 a = floor(centre.x - half, centre.y - half), b = floor(centre.x + half, centre.y - half),
             c = floor(centre.x + half, centre.y + half), d = floor(centre.x - half, centre.y + half);
  scene.soup.corners.push_back({a, b, c});
  scene.soup.corners.push_back({a, c, d});
  expectSameAnswersOnRaysInto(object, scene);
}

// A small object with a few triangles some 10^25 away: the scene's box is
// too wide for its areas to be floats, yet the SAH must still split the
// object finely (it measures such a box in a larger unit), and every
// variant must answer as brute force.
TEST(KdEquivalenceBeyondTheBox, EveryVariantAnswersWithTrianglesFarAway) {
  NamedScene scene{"teapot with far triangles", TriangleSoup(makeTeapot(10))};
  const Bounds3 object = finiteBox(scene.soup);
  const float far = 1e25f;
  scene.soup.corners.push_back({Vec3(far, far, far), Vec3(far, -far, far), Vec3(-far, far, far)});
  scene.soup.corners.push_back({Vec3(-far, -far, -far), Vec3(far, -far, -far), Vec3(-far, far, -far)});
  const KdTree tree = buildKdTree(scene.soup, fastOptions());
  EXPECT_GT(tree.leaves, 1000u) << "the SAH did not split the object";
  expectSameAnswersOnRaysInto(object, scene);
}

// A tie on a split plane: a ray in the room's plane y = 3 meets two wall
// triangles on their shared edge, on the wall z = 4, at the same t (the
// watertight test's, some 12 units in the last place before the t where
// the ray crosses the plane): every tree must still search the node beyond
// the plane (kHitSlack) and, as brute force, return the higher index.
TEST(KdEquivalenceOnAPlane, TiesOnASplitPlaneGoToTheHighestIndex) {
  const std::vector<NamedScene> scenes = differentialScenes();
  const NamedScene& room =
      *std::find_if(scenes.begin(), scenes.end(), [](const NamedScene& s) { return s.name == "room"; });
  const Ray ray{Vec3(0x1.52e0d6p+2f, 3, 0x1.ffa298p+1f), Vec3(-0x1.a8fe26p-1f, 0, 0x1.17fddcp-1f)};
  const float infinity = std::numeric_limits<float>::infinity();
  BruteForce brute(room.soup);
  auto brute_context = brute.makeContext<false>();
  Hit expected;
  ASSERT_TRUE(brute.nearestHit<WatertightTest>(ray, infinity, expected, brute_context));
  for (const KdTreeOptions& options : allKdVariants()) {
    const KdAccelerator tree(room.soup, buildKdTree(room.soup, options));
    auto context = tree.makeContext<false>();
    Hit hit;
    ASSERT_TRUE(tree.nearestHit<WatertightTest>(ray, infinity, hit, context)) << describe(options);
    EXPECT_EQ(hit.triangle, expected.triangle) << describe(options);
    EXPECT_EQ(hit.t, expected.t) << describe(options);
  }
}

// A ray starting at the hit of another (rays[from]), as shadow rays and
// secondary rays do.
struct RayFromHit {
  std::size_t from;
  Ray ray;
};

// From each hit of the rays (brute force's, Möller-Trumbore's test):
// pulled back towards the ray's origin, on the hit and pushed past it, a
// ray to a random point around the scene (a shadow ray to a light,
// reaching it at t = 1), one in a random direction and one in a random
// axis plane.
std::vector<RayFromHit> raysFromHits(const TriangleSoup& soup, const std::vector<Ray>& rays) {
  BruteForce brute(soup);
  auto context = brute.makeContext<false>();
  std::mt19937 random(13);
  const Bounds3 box = finiteBox(soup);
  const Bounds3 around(box.lo - box.extent(), box.hi + box.extent());
  std::vector<RayFromHit> from_hits;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    Hit hit;
    if (!brute.nearestHit<MollerTrumboreTest>(rays[i], std::numeric_limits<float>::infinity(), hit, context)) continue;
    for (float scale : {0.9999f, 1.0f, 1.0001f}) {
      const Vec3 origin = rays[i].origin + rays[i].direction * (hit.t * scale);
      Vec3 in_plane = randomDirection(random);
      in_plane[random() % 3] = 0;
      for (const Vec3& direction : {randomPoint(random, around) - origin, randomDirection(random), in_plane})
        from_hits.push_back({i, {origin, direction}});
    }
  }
  return from_hits;
}

// A tree's answers to the rays from hits: each ray's nearest hit and its
// any-hit query (t_max = 1), each right after the query of the ray whose
// hit it starts at (with ropes the search then begins in that hit's
// cluster) and after another ray's (another cluster's, which mostly does
// not hold the origin); and the tree's steps.
struct AnswersFromHits {
  std::vector<bool> found, occluded;
  std::vector<Hit> nearest;
  std::uint64_t steps = 0;
};

template <typename Test>
AnswersFromHits answersFromHits(const KdAccelerator& tree, const std::vector<Ray>& rays,
                                const std::vector<RayFromHit>& from_hits) {
  auto context = tree.makeContext<true>();
  const float infinity = std::numeric_limits<float>::infinity();
  AnswersFromHits answers;
  for (const RayFromHit& r : from_hits) {
    for (std::size_t start : {r.from, (r.from + 1) % rays.size()}) {
      Hit hit, ignored;
      tree.nearestHit<Test>(rays[start], infinity, ignored, context);
      answers.found.push_back(tree.nearestHit<Test>(r.ray, infinity, hit, context));
      answers.nearest.push_back(hit);
      tree.nearestHit<Test>(rays[start], infinity, ignored, context);
      answers.occluded.push_back(tree.occluded<Test>(r.ray, 1.0f, context));
    }
  }
  answers.steps = context.counter.counts.traversal_steps;
  return answers;
}

// With ropes a ray whose origin lies in the cell of the cluster where its
// context's last nearest hit was found searches from there, cell after
// cell; it must find what the search from the root finds, bit for bit, for
// rays from hits, for every variant with ropes against the same tree
// without them, on the differential scenes and a room of axis-aligned
// walls. On the teapot the bench's tree takes other steps with its ropes
// than without (so that the ropes were used: with its cluster groups, more
// for these rays, whose origins lie anywhere on the surface, where the
// course's image takes fewer).
TEST(KdEquivalenceFromHits, RopesFindWhatTheSearchFromTheRootFinds) {
  for (const NamedScene& scene : differentialScenes()) {
    const std::vector<Ray> rays = differentialRays(scene.soup, 1500, 11);
    const std::vector<RayFromHit> from_hits = raysFromHits(scene.soup, rays);
    for (TriangleTestKind kind : {TriangleTestKind::optimized, TriangleTestKind::moller_trumbore}) {
      withTriangleTest(kind, [&](auto test) {
        using Test = decltype(test);
        for (KdTreeOptions options : allKdVariants()) {
          if (!options.cluster_ropes) continue;
          const AnswersFromHits with =
              answersFromHits<Test>(KdAccelerator(scene.soup, buildKdTree(scene.soup, options)), rays, from_hits);
          options.cluster_ropes = false;
          const AnswersFromHits without =
              answersFromHits<Test>(KdAccelerator(scene.soup, buildKdTree(scene.soup, options)), rays, from_hits);
          int mismatches = 0;
          for (std::size_t q = 0; q < with.found.size() && mismatches < 5; ++q) {
            const bool same = with.found[q] == without.found[q] && with.occluded[q] == without.occluded[q] &&
                              (!with.found[q] || (with.nearest[q].triangle == without.nearest[q].triangle &&
                                                  with.nearest[q].t == without.nearest[q].t));
            if (same) continue;
            ++mismatches;
            ADD_FAILURE() << scene.name << ", " << describe(options) << ", from the hit of ray "
                          << from_hits[q / 2].from << (q % 2 ? ", after another ray" : "") << ": ropes "
                          << with.found[q] << " triangle " << with.nearest[q].triangle << " t " << with.nearest[q].t
                          << " occluded " << with.occluded[q] << "; from the root " << without.found[q]
                          << " triangle " << without.nearest[q].triangle << " t " << without.nearest[q].t
                          << " occluded " << without.occluded[q];
          }
          if (scene.name == "teapot" && options.leaf_cluster_size == 32) EXPECT_NE(with.steps, without.steps);
        }
      });
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Tests, KdEquivalence,
                         ::testing::Values(TriangleTestKind::plain, TriangleTestKind::optimized,
                                           TriangleTestKind::watertight, TriangleTestKind::moller_trumbore),
                         [](const auto& info) {
                           std::string test(name(info.param));
                           std::replace(test.begin(), test.end(), '-', '_');  // gtest's names allow no '-'
                           return test;
                         });

}  // namespace
}  // namespace kdtrace::testing
