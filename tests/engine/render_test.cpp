// Rendering: the camera's rays, the image's counts with any number of
// threads, the origin weight's effect on the course image, and the
// watertight test closing the gaps of shared edges. (That every rung of the
// ladder renders brute force's image is tested by ladder_test.py, over the
// rungs of scripts/ladder.py.)

#include "accel/accelerator.h"
#include "engine/test_scenes.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "scene/teapot.h"

#include <gtest/gtest.h>

#include <cmath>

namespace kdtrace::testing {
namespace {

// A look-at camera holds its rays' directions, not a view plane one unit
// from the eye: framing a box moved 1e5 from the origin gives the rays of
// the box at the origin (a plane next to an eye at 1e5 rounds to steps of
// a hundredth), and a box 10^25 across is framed at all (its diagonal's
// square is beyond the float range).
TEST(Camera, FramingKeepsItsRaysFarFromTheOriginAndForVastBoxes) {
  const Bounds3 box(Vec3(-1, -1, -1), Vec3(1, 2, 1));
  const Vec3 offset(1e5f, 1e5f, 1e5f);
  const Camera near = Camera::framing(box, 64, 64);
  const Camera far = Camera::framing(Bounds3(box.lo + offset, box.hi + offset), 64, 64);
  for (int y = 0; y < 64; y += 9)
    for (int x = 0; x < 64; x += 9) {
      const Vec3 a = normalize(near.primaryRay(x, y).direction), b = normalize(far.primaryRay(x, y).direction);
      EXPECT_GT(dot(a, b), 1 - 1e-6f) << "pixel " << x << ", " << y;
    }
  const Camera vast = Camera::framing(Bounds3(Vec3(-1e25f, -1e25f, -1e25f), Vec3(1e25f, 1e25f, 1e25f)), 64, 64);
  const Ray ray = vast.primaryRay(32, 32);
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_TRUE(std::isfinite(ray.origin[axis]));
    EXPECT_TRUE(std::isfinite(ray.direction[axis]));
  }
  EXPECT_GT(length(ray.origin), 1e25f);
  EXPECT_NEAR(length(Vec3(3e25f, 4e25f, 0)) / 5e25f, 1, 1e-6);
  EXPECT_NEAR(length(Vec3(3e-25f, 4e-25f, 0)) / 5e-25f, 1, 1e-6);
}

// Weighing the shadow rays that start on the surface (the quickest
// preset's origin weight) gives the course's teapot a tree whose shadow
// rays make a tenth fewer tests or more, to the same answers; the primary
// rays' tests fall too, in about as many steps. (On the ladder's rung of
// the weight, before the cluster groups: with them the weighted tree takes
// 5 % more steps than the plain one on this image, and 0.98 of its time.)
TEST(Render, OriginWeightCutsTheShadowRaysTests) {
  const Mesh mesh = makeTeapot();
  const TriangleSoup soup(mesh);
  KdTreeOptions options = quickestOptions(soup.size());
  ASSERT_EQ(options.origin_weight, 0.5f);
  options.cluster_group_size = 0;
  const Accelerator weighted = makeAccelerator(soup, {"weighted", options});
  options.origin_weight = 0;
  const Accelerator plain = makeAccelerator(soup, {"plain", options});
  RenderSettings settings;
  settings.test = TriangleTestKind::moller_trumbore;
  const auto statistics = [&](const Accelerator& accelerator) {
    return render(mesh, accelerator, Camera::course(256, 256), CourseLighting(), settings).statistics;
  };
  const RenderStatistics a = statistics(weighted), b = statistics(plain);
  EXPECT_EQ(a.hits, b.hits);
  EXPECT_EQ(a.occluded, b.occluded);
  EXPECT_LT(a.shadow.intersection_tests, 0.9 * b.shadow.intersection_tests);
  EXPECT_LT(a.primary.intersection_tests, 0.9 * b.primary.intersection_tests);
  EXPECT_LT(a.total().traversal_steps, 1.05 * b.total().traversal_steps);
}

TEST(Render, CountsRaysHitsAndShadows) {
  const Mesh mesh = makeTeapot();
  const TriangleSoup soup(mesh);
  RenderSettings settings;
  RenderResult result = render(mesh, makeAccelerator(soup, AcceleratorChoice()), Camera::course(256, 256),
                               CourseLighting(), settings);
  const RenderStatistics& s = result.statistics;
  EXPECT_EQ(s.primary_rays, 65536u);
  EXPECT_EQ(s.shadow_rays, s.hits);
  // The course's teapot: 17,367 hits, 977 occluded; the project's is a few
  // rays different at the silhouette.
  EXPECT_NEAR(double(s.hits), 17367, 10);
  EXPECT_NEAR(double(s.occluded), 977, 10);
  EXPECT_GT(s.primary.intersection_tests, s.hits);
  EXPECT_GT(s.primary.traversal_steps, s.primary_rays);
}

// Tiles on threads change the order of the rays, not their answers: the
// image and every count are those of one thread.
TEST(Render, ThreadsGiveTheSameImageAndCounts) {
  const Mesh mesh = makeTeapot();
  const TriangleSoup soup(mesh);
  const Accelerator accelerator = makeAccelerator(soup, AcceleratorChoice());
  RenderSettings settings;
  settings.heatmap = Heatmap::tests;
  RenderResult one = render(mesh, accelerator, Camera::course(256, 256), CourseLighting(), settings);
  settings.threads = 3;
  RenderResult three = render(mesh, accelerator, Camera::course(256, 256), CourseLighting(), settings);
  EXPECT_TRUE(one.image.rgb() == three.image.rgb());
  EXPECT_TRUE(one.heat == three.heat);
  EXPECT_EQ(one.statistics.hits, three.statistics.hits);
  EXPECT_EQ(one.statistics.occluded, three.statistics.occluded);
  EXPECT_EQ(one.statistics.total().intersection_tests, three.statistics.total().intersection_tests);
  EXPECT_EQ(one.statistics.total().traversal_steps, three.statistics.total().traversal_steps);
  EXPECT_EQ(one.statistics.total().leaves_visited, three.statistics.total().leaves_visited);
}

TEST(Render, UncountedRenderCountsNothing) {
  const Mesh mesh = makeTeapot(4);
  const TriangleSoup soup(mesh);
  RenderSettings settings;
  settings.counting = false;
  settings.width = settings.height = 32;
  RenderResult result = render(mesh, makeAccelerator(soup, AcceleratorChoice()), Camera::course(32, 32),
                               CourseLighting(), settings);
  EXPECT_EQ(result.statistics.total().intersection_tests, 0u);
  EXPECT_GT(result.statistics.hits, 0u);
}

// A closed mesh, a grid of triangles over the six faces of a cube: rays
// from inside aimed exactly at grid vertices and edges. The watertight test
// finds a hit for every one; that is what it is for.
TEST(Render, WatertightTestLetsNoRayThroughAClosedMesh) {
  TriangleSoup cube;
  const int n = 7;
  for (int axis = 0; axis < 3; ++axis)
    for (float side : {-1.0f, 1.0f})
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          auto corner = [&](int a, int b) {
            Vec3 p;
            p[axis] = side;
            p[(axis + 1) % 3] = -1 + 2.0f * a / n;
            p[(axis + 2) % 3] = -1 + 2.0f * b / n;
            return p;
          };
          cube.corners.push_back({corner(i, j), corner(i + 1, j), corner(i + 1, j + 1)});
          cube.corners.push_back({corner(i, j), corner(i + 1, j + 1), corner(i, j + 1)});
        }
  KdAccelerator tree(cube, buildKdTree(cube, fastOptions()));
  auto context = tree.makeContext<false>();
  std::mt19937 random(5);
  int misses = 0, rays = 0;
  for (const auto& triangle : cube.corners) {
    for (const Vec3& target : {triangle[0], (triangle[0] + triangle[1]) * 0.5f, (triangle[1] + triangle[2]) * 0.5f}) {
      Vec3 origin = randomPoint(random, Bounds3(Vec3(-0.9f, -0.9f, -0.9f), Vec3(0.9f, 0.9f, 0.9f)));
      Hit hit;
      ++rays;
      misses += !tree.nearestHit<WatertightTest>({origin, target - origin}, 10.0f, hit, context);
    }
  }
  EXPECT_EQ(misses, 0) << "of " << rays << " rays";
}

}  // namespace
}  // namespace kdtrace::testing
