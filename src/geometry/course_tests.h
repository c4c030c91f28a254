#pragma once
// The course's two ray/triangle tests (SPEC.md): the ray's hit with the
// triangle's plane, then inside-outside tests against the three edges with
// cross products, boundaries included.
//  - plain: computes everything, barycentrics from the lengths of the
//    sub-triangles' normals (three square roots), and only then compares
//    t with t_max;
//  - optimized: rejects t > t_max right after computing t, and the
//    barycentrics come last, from ratios of squared lengths (two roots).
// The arithmetic is the classic program's, step by step.

#include "geometry/ray.h"

#include <cmath>

namespace kdtrace {
namespace course_test {

// The plane hit: false for rays within about 1e-6 of parallel to the plane
// (relative to the lengths involved), zero-area triangles and t < 0.
inline bool hitPlane(const Ray& ray, const Vec3& a, const Vec3& normal, float& t) {
  float denominator = dot(normal, ray.direction);
  float scale = dot(normal, normal) * dot(ray.direction, ray.direction);
  if (!(denominator * denominator > 1e-12f * scale)) return false;
  t = (dot(normal, a) - dot(normal, ray.origin)) / denominator;
  return t >= 0;
}

// The edge tests; keeps the sub-triangles' normals opposite a and b.
inline bool insideEdges(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c,
                        const Vec3& normal, Vec3& opposite_a, Vec3& opposite_b) {
  if (dot(normal, cross(b - a, p - a)) < 0) return false;
  opposite_a = cross(c - b, p - b);
  if (dot(normal, opposite_a) < 0) return false;
  opposite_b = cross(a - c, p - c);
  return !(dot(normal, opposite_b) < 0);
}

// Both tests need nothing prepared per ray but the ray itself.
struct RayAsPrepared {
  using Prepared = Ray;
  static Prepared prepare(const Ray& ray) { return ray; }
};

}  // namespace course_test

struct PlainTest : course_test::RayAsPrepared {
  static bool intersect(const Ray& ray, const Vec3& a, const Vec3& b, const Vec3& c, float t_max,
                        Hit& hit) {
    Vec3 normal = cross(b - a, c - a), opposite_a, opposite_b;
    float t;
    if (!course_test::hitPlane(ray, a, normal, t)) return false;
    if (!course_test::insideEdges(ray.at(t), a, b, c, normal, opposite_a, opposite_b)) return false;
    float area = length(normal);
    float u = length(opposite_a) / area, v = length(opposite_b) / area;
    if (t > t_max) return false;
    hit.t = t;
    hit.u = u;
    hit.v = v;
    return true;
  }
};

struct OptimizedTest : course_test::RayAsPrepared {
  static bool intersect(const Ray& ray, const Vec3& a, const Vec3& b, const Vec3& c, float t_max,
                        Hit& hit) {
    Vec3 normal = cross(b - a, c - a), opposite_a, opposite_b;
    float t;
    if (!course_test::hitPlane(ray, a, normal, t)) return false;
    if (t > t_max) return false;
    if (!course_test::insideEdges(ray.at(t), a, b, c, normal, opposite_a, opposite_b)) return false;
    float squared_area = dot(normal, normal);
    hit.t = t;
    hit.u = std::sqrt(dot(opposite_a, opposite_a) / squared_area);
    hit.v = std::sqrt(dot(opposite_b, opposite_b) / squared_area);
    return true;
  }
};

}  // namespace kdtrace
