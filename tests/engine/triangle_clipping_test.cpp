// Perfect splits' clipping: a straddler is clipped to its box once and the
// polygon parted at the split plane; each part's bounds hold every point of
// the triangle on its side within the box, and little more.

#include "geometry/triangle_clipping.h"

#include <gtest/gtest.h>

#include <random>

namespace kdtrace::testing {
namespace {

bool contains(const Bounds3& b, const Vec3& p) {
  return b.lo.x <= p.x && p.x <= b.hi.x && b.lo.y <= p.y && p.y <= b.hi.y && b.lo.z <= p.z && p.z <= b.hi.z;
}

TEST(TriangleClipping, PartsACrossingTriangleAtThePlane) {
  const std::array<Vec3, 3> triangle{Vec3{0, 0, 0.5f}, Vec3{1, 0, 0.5f}, Vec3{0, 1, 0.5f}};
  const Bounds3 box({0, 0, 0}, {1, 1, 1});
  const PartBounds parts = clippedPartBounds(triangle, box, 0, 0.5f);
  // Below x = 0.5 the triangle keeps its full height; above it, the
  // hypotenuse y = 1 - x leaves half.
  EXPECT_EQ(parts.below.lo.x, 0.0f);
  EXPECT_EQ(parts.below.hi.x, 0.5f);
  EXPECT_NEAR(parts.below.hi.y, 1.0f, 1e-5f);
  EXPECT_EQ(parts.above.lo.x, 0.5f);
  EXPECT_NEAR(parts.above.hi.x, 1.0f, 1e-5f);
  EXPECT_NEAR(parts.above.hi.y, 0.5f, 1e-5f);
  EXPECT_GE(parts.above.hi.y, 0.5f);  // conservative: never inside the true part
  for (const Bounds3& b : {parts.below, parts.above}) EXPECT_NEAR(b.lo.z, 0.5f, 1e-5f);
}

TEST(TriangleClipping, ATriangleOnOneSideLeavesTheOtherEmpty) {
  const std::array<Vec3, 3> triangle{Vec3{0.1f, 0.1f, 0.1f}, Vec3{0.4f, 0.2f, 0.3f}, Vec3{0.2f, 0.4f, 0.2f}};
  const PartBounds parts = clippedPartBounds(triangle, Bounds3({0, 0, 0}, {1, 1, 1}), 1, 0.5f);
  EXPECT_TRUE(parts.above.isEmpty());
  ASSERT_FALSE(parts.below.isEmpty());
  for (const Vec3& p : triangle) EXPECT_TRUE(contains(parts.below, p));
  EXPECT_NEAR(parts.below.hi.y, 0.4f, 1e-5f);
}

TEST(TriangleClipping, ATriangleMissingTheBoxHasNoParts) {
  const std::array<Vec3, 3> triangle{Vec3{2, 2, 2}, Vec3{3, 2, 2}, Vec3{2, 3, 2}};
  const PartBounds parts = clippedPartBounds(triangle, Bounds3({0, 0, 0}, {1, 1, 1}), 2, 0.5f);
  EXPECT_TRUE(parts.below.isEmpty());
  EXPECT_TRUE(parts.above.isEmpty());
}

// Random triangles, boxes and planes: every sampled point of the triangle
// inside the box lies in the bounds of its side's part, which lie within
// that side's half of the box.
TEST(TriangleClipping, PartBoundsHoldEveryPointOfTheirSide) {
  std::mt19937 random(11);
  std::uniform_real_distribution<float> unit(0, 1);
  const auto point = [&] { return Vec3{unit(random), unit(random), unit(random)}; };
  for (int trial = 0; trial < 2000; ++trial) {
    const std::array<Vec3, 3> triangle{point() * 2 - Vec3{0.5f, 0.5f, 0.5f}, point() * 2 - Vec3{0.5f, 0.5f, 0.5f},
                                       point() * 2 - Vec3{0.5f, 0.5f, 0.5f}};
    Bounds3 box;
    box.extend(point());
    box.extend(point());
    const int axis = trial % 3;
    const float position = box.lo[axis] + unit(random) * (box.hi[axis] - box.lo[axis]);
    const PartBounds parts = clippedPartBounds(triangle, box, axis, position);
    Bounds3 below_half = box, above_half = box;
    below_half.hi[axis] = position;
    above_half.lo[axis] = position;
    for (int sample = 0; sample < 50; ++sample) {
      float u = unit(random), v = unit(random);
      if (u + v > 1) u = 1 - u, v = 1 - v;
      const Vec3 p = triangle[0] * (1 - u - v) + triangle[1] * u + triangle[2] * v;
      if (contains(below_half, p)) EXPECT_TRUE(contains(parts.below, p)) << "trial " << trial;
      if (contains(above_half, p)) EXPECT_TRUE(contains(parts.above, p)) << "trial " << trial;
    }
    if (!parts.below.isEmpty()) EXPECT_TRUE(contains(below_half, parts.below.lo) && contains(below_half, parts.below.hi));
    if (!parts.above.isEmpty()) EXPECT_TRUE(contains(above_half, parts.above.lo) && contains(above_half, parts.above.hi));
  }
}

// A large triangle through a small box (a floor through the cells of a
// small object), near the origin and far from it: a crossing rounds by
// units of the triangle's coordinates, not the box's, and the parts must
// still hold every point of the triangle in the box. Points are taken near
// a point of the triangle inside the box, in double precision.
TEST(TriangleClipping, PartBoundsHoldALargeTrianglesPointsInASmallBox) {
  struct Case {
    float size, box, offset;
  };
  for (const Case& c : {Case{1000, 1e-3f, 0}, Case{1000, 1e-6f, 0}, Case{10, 1e-2f, 1e6f}}) {
    SCOPED_TRACE("triangle " + std::to_string(c.size) + ", box " + std::to_string(c.box) + " at " +
                 std::to_string(c.offset));
    std::mt19937 random(5);
    std::uniform_real_distribution<float> unit(0, 1), large(-c.size, c.size);
    const Vec3 origin{c.offset, c.offset, c.offset};
    const Bounds3 box(origin, origin + Vec3{c.box, c.box, c.box});
    int failures = 0;
    for (int trial = 0; trial < 5000 && failures < 5; ++trial) {
      const Vec3 inside = origin + Vec3{unit(random), unit(random), unit(random)} * c.box;
      const Vec3 a = origin + Vec3{large(random), large(random), large(random)};
      const Vec3 b = origin + Vec3{large(random), large(random), large(random)};
      const float u = 0.3f, v = 0.3f;
      const Vec3 e = (inside - a * u - b * v) * (1 / (1 - u - v));  // so that inside lies on the triangle
      const int axis = trial % 3;
      const float position = box.lo[axis] + unit(random) * c.box;
      const PartBounds parts = clippedPartBounds({a, b, e}, box, axis, position);
      Bounds3 below_half = box, above_half = box;
      below_half.hi[axis] = position;
      above_half.lo[axis] = position;
      const double spread = double(c.box) / c.size;
      for (int sample = 0; sample < 20; ++sample) {
        const double su = u + (unit(random) - 0.5) * spread, sv = v + (unit(random) - 0.5) * spread;
        const double sw = 1 - su - sv;
        Vec3 p;
        for (int k = 0; k < 3; ++k) p[k] = static_cast<float>(sw * e[k] + su * a[k] + sv * b[k]);
        const bool lost = (contains(below_half, p) && !contains(parts.below, p)) ||
                          (contains(above_half, p) && !contains(parts.above, p));
        if (lost && ++failures <= 5) ADD_FAILURE() << "trial " << trial << ": a point of the triangle is outside its part";
      }
    }
  }
}

}  // namespace
}  // namespace kdtrace::testing
