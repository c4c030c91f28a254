#include "scene/teapot.h"

#include <gtest/gtest.h>

#include <limits>

namespace kdtrace {
namespace {

TEST(Teapot, CourseTessellationHas6320Triangles) {
  EXPECT_EQ(makeTeapot(10).triangles.size(), 6320u);
}

TEST(Teapot, EveryTessellationDropsOnlyThePoleTriangles) {
  // 32 patches of 2 N^2 triangles; 8 patches end in a pole, losing N each.
  for (int n : {1, 2, 5, 16, 40, 160}) {
    EXPECT_EQ(makeTeapot(n).triangles.size(), 64u * n * n - 8u * n) << "N = " << n;
  }
}

TEST(Teapot, HasTheCourseTeapotsBoundingBox) {
  Mesh mesh = makeTeapot(10);
  Vec3 low(std::numeric_limits<float>::max(), std::numeric_limits<float>::max(),
           std::numeric_limits<float>::max());
  Vec3 high = -low;
  for (const Vec3& p : mesh.positions) {
    for (int axis = 0; axis < 3; ++axis) {
      low[axis] = std::min(low[axis], p[axis]);
      high[axis] = std::max(high[axis], p[axis]);
    }
  }
  const Vec3 course_low(-3, 0, -2), course_high(3.434f, 3.15f, 2);
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(low[axis], course_low[axis], 1e-5) << "axis " << axis;
    EXPECT_NEAR(high[axis], course_high[axis], 1e-5) << "axis " << axis;
  }
}

TEST(Teapot, EveryVertexIsUsedAndHasAUnitNormal) {
  Mesh mesh = makeTeapot(10);
  ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
  std::vector<bool> used(mesh.positions.size());
  for (const auto& t : mesh.triangles)
    for (auto index : t) used.at(index) = true;
  for (std::size_t i = 0; i < used.size(); ++i) {
    EXPECT_TRUE(used[i]) << "vertex " << i;
    EXPECT_NEAR(length(mesh.normals[i]), 1.0f, 1e-5f) << "vertex " << i;
  }
}

TEST(Teapot, NoTriangleHasZeroArea) {
  Mesh mesh = makeTeapot(10);
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    Vec3 n = cross(mesh.vertex(i, 1) - mesh.vertex(i, 0), mesh.vertex(i, 2) - mesh.vertex(i, 0));
    EXPECT_GT(length(n), 0.0f) << "triangle " << i;
  }
}

// The winding and the vertex normals agree: each corner's normal lies on
// the front side of its triangle.
TEST(Teapot, VertexNormalsAgreeWithTheWinding) {
  Mesh mesh = makeTeapot(10);
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    Vec3 face = normalize(
        cross(mesh.vertex(i, 1) - mesh.vertex(i, 0), mesh.vertex(i, 2) - mesh.vertex(i, 0)));
    for (int corner = 0; corner < 3; ++corner)
      EXPECT_GT(dot(face, mesh.normals[mesh.triangles[i][corner]]), 0.0f)
          << "triangle " << i << " corner " << corner;
  }
}

// The body's normals point away from the vertical axis (outwards).
TEST(Teapot, BodyNormalsPointOutwards) {
  Mesh mesh = makeTeapot(10);
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    const Vec3& p = mesh.positions[i];
    bool on_body = std::abs(p.x) < 1.2f && p.y > 0.3f && p.y < 2.2f;  // clear of spout and handle
    if (!on_body) continue;
    Vec3 radial = normalize(Vec3(p.x, 0, p.z));
    EXPECT_GT(dot(radial, mesh.normals[i]), 0.0f) << "vertex " << i;
  }
}

// With triangles wound counter-clockwise seen from outside, the signed
// volume the surface encloses is positive (the teapot holds about 26 cubic
// units; the handle and spout overlap the body, which adds a little).
TEST(Teapot, TrianglesFaceOutwards) {
  Mesh mesh = makeTeapot(10);
  double volume = 0;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
    volume += dot(mesh.vertex(i, 0), cross(mesh.vertex(i, 1), mesh.vertex(i, 2))) / 6.0;
  EXPECT_GT(volume, 20.0);
  EXPECT_LT(volume, 40.0);
}

TEST(Teapot, PoleNormalsPointAlongTheAxis) {
  Mesh mesh = makeTeapot(10);
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    const Vec3& p = mesh.positions[i];
    if (std::abs(p.x) > 1e-6f || std::abs(p.z) > 1e-6f) continue;
    EXPECT_NEAR(std::abs(mesh.normals[i].y), 1.0f, 1e-4f) << "pole vertex at y = " << p.y;
  }
}

TEST(Teapot, RejectsTessellationsOutOfRange) {
  EXPECT_THROW(makeTeapot(0), std::invalid_argument);
  EXPECT_THROW(makeTeapot(1001), std::invalid_argument);
}

}  // namespace
}  // namespace kdtrace
