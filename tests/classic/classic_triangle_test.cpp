// The course's plain and optimised ray/triangle tests.

#include "classic_scene.h"

#include <gtest/gtest.h>

namespace classic_test {
namespace {

// The triangle (0,0,0), (1,0,0), (0,1,0) in the plane z = 0, rays from z = 2.
class ClassicTriangle : public ::testing::Test {
protected:
  Triangle<FLOAT> triangle{Vec(0, 0, 0), Vec(1, 0, 0), Vec(0, 1, 0),
                           Vec(0, 0, 1), Vec(0, 0, 1), Vec(0, 0, 1)};
  FLOAT t = -1, u = -1, v = -1;

  bool plain(const Vec& origin, const Vec& direction) {
    return triangle.intersects(origin, direction, t, u, v);
  }
  bool optimised(const Vec& origin, const Vec& direction, FLOAT minimum_t = INFINITY) {
    return triangle.intersects(origin, direction, t, u, v, minimum_t);
  }
};

TEST_F(ClassicTriangle, BothTestsFindAHitWithItsBarycentrics) {
  for (int variant = 0; variant < 2; ++variant) {
    Vec origin(0.2, 0.3, 2), direction(0, 0, -1);
    ASSERT_TRUE(variant == 0 ? plain(origin, direction) : optimised(origin, direction));
    EXPECT_FLOAT_EQ(t, 2);
    EXPECT_FLOAT_EQ(u, 0.5);  // weight of (0,0,0): 1 - 0.2 - 0.3
    EXPECT_FLOAT_EQ(v, 0.2);  // weight of (1,0,0)
  }
}

TEST_F(ClassicTriangle, BothTestsMissOutsideTheTriangle) {
  EXPECT_FALSE(plain(Vec(0.6, 0.6, 2), Vec(0, 0, -1)));
  EXPECT_FALSE(optimised(Vec(0.6, 0.6, 2), Vec(0, 0, -1)));
  EXPECT_FALSE(plain(Vec(-0.1, 0.5, 2), Vec(0, 0, -1)));
  EXPECT_FALSE(optimised(Vec(0.5, -0.1, 2), Vec(0, 0, -1)));
}

TEST_F(ClassicTriangle, EdgesAndCornersCountAsInside) {
  EXPECT_TRUE(plain(Vec(0.5, 0, 2), Vec(0, 0, -1)));
  EXPECT_TRUE(optimised(Vec(0, 0.5, 2), Vec(0, 0, -1)));
  EXPECT_TRUE(optimised(Vec(0.5, 0.5, 2), Vec(0, 0, -1)));
  EXPECT_TRUE(plain(Vec(1, 0, 2), Vec(0, 0, -1)));
}

TEST_F(ClassicTriangle, ParallelRaysAreRejected) {
  EXPECT_FALSE(plain(Vec(-1, 0.2, 0), Vec(1, 0, 0)));  // in the plane itself
  EXPECT_FALSE(optimised(Vec(-1, 0.2, 1), Vec(1, 0, 0)));
}

TEST_F(ClassicTriangle, HitsBehindTheOriginAreRejected) {
  EXPECT_FALSE(plain(Vec(0.2, 0.2, 2), Vec(0, 0, 1)));
  EXPECT_FALSE(optimised(Vec(0.2, 0.2, -2), Vec(0, 0, -1)));
}

TEST_F(ClassicTriangle, BackFacesAreHitToo) {
  EXPECT_TRUE(plain(Vec(0.2, 0.2, -2), Vec(0, 0, 1)));
  EXPECT_TRUE(optimised(Vec(0.2, 0.2, -2), Vec(0, 0, 1)));
}

TEST_F(ClassicTriangle, OptimisedTestRejectsHitsBeyondMinimumT) {
  EXPECT_FALSE(optimised(Vec(0.2, 0.3, 2), Vec(0, 0, -1), 1.5));
  EXPECT_TRUE(optimised(Vec(0.2, 0.3, 2), Vec(0, 0, -1), 2));  // equal t is accepted
  EXPECT_TRUE(optimised(Vec(0.2, 0.3, 2), Vec(0, 0, -1), 2.5));
}

TEST_F(ClassicTriangle, TestsCountThemselvesInTheStatistics) {
  unsigned long long tests = stats.no_ray_triangle_intersection_tests;
  unsigned long long found = stats.no_ray_triangle_intersections_found;
  plain(Vec(0.2, 0.3, 2), Vec(0, 0, -1));
  optimised(Vec(0.2, 0.3, 2), Vec(0, 0, -1), 1);
  optimised(Vec(0.9, 0.9, 2), Vec(0, 0, -1));
  optimised(Vec(0.1, 0.1, 2), Vec(0, 0, -1));
  EXPECT_EQ(stats.no_ray_triangle_intersection_tests - tests, 4u);
  EXPECT_EQ(stats.no_ray_triangle_intersections_found - found, 2u);
}

TEST_F(ClassicTriangle, ZeroAreaTrianglesAreNeverHit) {
  Triangle<FLOAT> line(Vec(0, 0, 0), Vec(1, 0, 0), Vec(2, 0, 0), Vec(), Vec(), Vec());
  Triangle<FLOAT> point(Vec(1, 1, 1), Vec(1, 1, 1), Vec(1, 1, 1), Vec(), Vec(), Vec());
  EXPECT_FALSE(line.intersects(Vec(1, 0, 2), Vec(0, 0, -1), t, u, v));
  EXPECT_FALSE(point.intersects(Vec(1, 1, 2), Vec(0, 0, -1), t, u, v, INFINITY));
}

}  // namespace
}  // namespace classic_test
