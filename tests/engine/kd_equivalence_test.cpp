// Every k-d tree variant returns exactly brute force's answers: the same
// nearest triangle at the same t (bit for bit: the engine is built without
// fused multiply-adds, so every path computes a test identically), the same
// any-hit answers, on the teapot and on degenerate scenes, for rays from
// outside, from inside, from split planes and with zero direction
// components: 35 variants (24 combinations, the fast preset with either
// bounds, trees with leaf blocks, with binned upper levels and with leaf
// clusters) x 4 tests x 6 scenes x 3,000 rays, 2.5 million queries of each
// kind. With Möller-Trumbore's test the leaf blocks are tested a block at a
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

Bounds3 boxOf(const TriangleSoup& soup) {
  Bounds3 box;
  for (std::size_t i = 0; i < soup.size(); ++i) box.extend(soup.bounds(i));
  return box;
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
  const Bounds3 object = boxOf(scene.soup);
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
  const Bounds3 object = boxOf(scene.soup);
  const float far = 1e25f;
  scene.soup.corners.push_back({Vec3(far, far, far), Vec3(far, -far, far), Vec3(-far, far, far)});
  scene.soup.corners.push_back({Vec3(-far, -far, -far), Vec3(far, -far, -far), Vec3(-far, far, -far)});
  const KdTree tree = buildKdTree(scene.soup, fastOptions());
  EXPECT_GT(tree.leaves, 1000u) << "the SAH did not split the object";
  expectSameAnswersOnRaysInto(object, scene);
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
