// The face diagonals' slabs around a scene: they reject rays that pass
// outside them, never a ray that hits a triangle (rays aimed at the very
// corners that bound the slabs included), never on a NaN, and a scene
// without finite corners, or as wide as the float range, has none.

#include "accel/brute_force.h"
#include "engine/test_scenes.h"
#include "geometry/diagonal_slabs.h"
#include "geometry/moller_trumbore_test.h"
#include "scene/teapot.h"

#include <gtest/gtest.h>

#include <limits>

namespace kdtrace::testing {
namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();

// The octahedron |x| + |y| + |z| <= 1: its box is [-1, 1]^3, its slabs
// -1 <= x + y <= 1 and so on.
TriangleSoup octahedron() {
  TriangleSoup soup;
  for (float sx : {-1.0f, 1.0f})
    for (float sy : {-1.0f, 1.0f})
      for (float sz : {-1.0f, 1.0f}) soup.corners.push_back({Vec3(sx, 0, 0), Vec3(0, sy, 0), Vec3(0, 0, sz)});
  return soup;
}

DiagonalSlabs slabsAround(const TriangleSoup& soup) {
  return DiagonalSlabs(soup.corners, finiteBox(soup));
}

// Whether the slabs reject the ray over its interval in the scene's box
// (false for a ray missing the box).
bool rejects(const DiagonalSlabs& slabs, const Bounds3& box, const Ray& ray) {
  float t_enter, t_exit;
  return box.intersect(ray, kInfinity, t_enter, t_exit) && slabs.missedBy(ray, t_enter, t_exit);
}

TEST(DiagonalSlabs, RejectARayThroughTheBoxButOutsideTheSlabs) {
  const TriangleSoup soup = octahedron();
  const DiagonalSlabs slabs = slabsAround(soup);
  const Bounds3 box = finiteBox(soup);
  ASSERT_TRUE(slabs.usable());
  // Through the box's edge region x + y = 1.8, along z: inside the box,
  // outside the slab of (1, 1, 0).
  EXPECT_TRUE(rejects(slabs, box, {Vec3(0.9f, 0.9f, -5), Vec3(0, 0, 1)}));
  EXPECT_TRUE(rejects(slabs, box, {Vec3(-0.9f, 5, 0.9f), Vec3(0, -1, 0)}));
  // x + y = 0.9: within every slab, and it hits the octahedron.
  EXPECT_FALSE(rejects(slabs, box, {Vec3(0.45f, 0.45f, -5), Vec3(0, 0, 1)}));
  // Just within the margin of the slab's side x + y = 1.
  EXPECT_FALSE(rejects(slabs, box, {Vec3(0.5f, 0.50001f, -5), Vec3(0, 0, 1)}));
}

TEST(DiagonalSlabs, NeverRejectARayWithANaN) {
  const TriangleSoup soup = octahedron();
  const DiagonalSlabs slabs = slabsAround(soup);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(slabs.missedBy({Vec3(0.9f, nan, -5), Vec3(0, 0, 1)}, 4, 6));
  EXPECT_FALSE(slabs.missedBy({Vec3(0.9f, 0.9f, -5), Vec3(nan, 0, 1)}, 4, 6));
  EXPECT_FALSE(slabs.missedBy({Vec3(0.9f, 0.9f, -5), Vec3(0, 0, 1)}, nan, 6));
  EXPECT_FALSE(slabs.missedBy({Vec3(0.9f, 0.9f, -5), Vec3(0, 0, 1)}, 4, nan));
}

// A scene without finite corners has no slabs, nor one as wide as the
// float range, whose corners' offsets from its centre could overflow.
TEST(DiagonalSlabs, NoneWithoutFiniteCornersOrBeyondTheFloatRange) {
  TriangleSoup soup;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  soup.corners.push_back({Vec3(nan, 0, 0), Vec3(0, kInfinity, 0), Vec3(0, 0, nan)});
  EXPECT_FALSE(slabsAround(soup).usable());
  TriangleSoup wide;
  const float largest = std::numeric_limits<float>::max();
  wide.corners.push_back({Vec3(-largest, 0, 0), Vec3(largest, 1, 0), Vec3(0, 0, 1)});
  EXPECT_FALSE(slabsAround(wide).usable());
  EXPECT_FALSE(DiagonalSlabs().usable());
  EXPECT_FALSE(DiagonalSlabs().missedBy({Vec3(0.9f, 0.9f, -5), Vec3(0, 0, 1)}, 4, 6));
}

// The corners at which each slab's bounds lie: for each face diagonal n,
// the corners of least and greatest n . p.
std::vector<Vec3> extremeCorners(const TriangleSoup& soup) {
  const Vec3 diagonals[6] = {{1, 1, 0}, {1, -1, 0}, {1, 0, 1}, {1, 0, -1}, {0, 1, 1}, {0, 1, -1}};
  std::vector<Vec3> extremes;
  for (const Vec3& n : diagonals) {
    Vec3 lowest, highest;
    double lo = kInfinity, hi = -kInfinity;
    for (const auto& triangle : soup.corners)
      for (const Vec3& p : triangle) {
        const double along = double(n.x) * p.x + double(n.y) * p.y + double(n.z) * p.z;
        if (along < lo) lo = along, lowest = p;
        if (along > hi) hi = along, highest = p;
      }
    extremes.push_back(lowest);
    extremes.push_back(highest);
  }
  return extremes;
}

// Rays from around each differential scene's box aimed at its triangles:
// at the corners that bound each slab (the rays most likely to be lost by
// rounding), at random corners and at random points of triangles. No ray
// brute force finds a hit for is rejected. Of the rays aimed at random
// points of the teapot's box that enter it and miss the teapot, at least
// a quarter are.
TEST(DiagonalSlabs, NeverRejectARayThatHitsATriangle) {
  for (const NamedScene& scene : differentialScenes()) {
    const Bounds3 box = finiteBox(scene.soup);
    const DiagonalSlabs slabs = slabsAround(scene.soup);
    const BruteForce brute(scene.soup);
    auto context = brute.makeContext<false>();
    const std::vector<Vec3> extremes = extremeCorners(scene.soup);
    std::mt19937 random(5);
    const Vec3 margin = box.extent() + Vec3(1, 1, 1);
    const Bounds3 around(box.lo - margin, box.hi + margin);
    std::uniform_real_distribution<float> unit(0, 1);
    int hits = 0, misses_in_box = 0, rejected_misses = 0;
    for (int i = 0; i < 8000; ++i) {
      const auto& corners = scene.soup.corners[random() % scene.soup.size()];
      const float a = unit(random), b = (1 - a) * unit(random);
      const bool into_box = i % 4 == 3;
      const Vec3 target = i % 4 == 0   ? extremes[random() % extremes.size()]
                          : i % 4 == 1 ? corners[random() % 3]
                          : i % 4 == 2 ? corners[0] + (corners[1] - corners[0]) * a + (corners[2] - corners[0]) * b
                                       : randomPoint(random, box);
      const Vec3 origin = randomPoint(random, around);
      const Ray ray{origin, target - origin};
      Hit hit;
      const bool found = brute.nearestHit<MollerTrumboreTest>(ray, kInfinity, hit, context);
      float t_enter, t_exit;
      const bool rejected = rejects(slabs, box, ray);
      if (found) {
        ++hits;
        EXPECT_FALSE(rejected) << scene.name << ", ray " << i << " hits triangle " << hit.triangle;
      } else if (into_box && box.intersect(ray, kInfinity, t_enter, t_exit)) {
        ++misses_in_box;
        rejected_misses += rejected;
      }
    }
    EXPECT_GT(hits, 1000) << scene.name;
    if (scene.name == "teapot")
      EXPECT_GT(4 * rejected_misses, misses_in_box) << rejected_misses << " of " << misses_in_box;
  }
}

}  // namespace
}  // namespace kdtrace::testing
