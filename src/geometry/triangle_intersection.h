#pragma once
// The course's optimised ray/triangle test: the ray's hit with the
// triangle's plane, rejected early when it lies behind the origin or beyond
// t_max, then inside-outside tests against the three edges; barycentrics
// from ratios of squared sub-triangle areas.

#include "geometry/ray.h"

#include <cmath>

namespace kdtrace {

// Returns true and fills t, u, v when the ray meets the triangle (a, b, c)
// at 0 <= t <= t_max. Rays within about 1e-6 of parallel to its plane, and
// zero-area triangles, never hit.
inline bool intersectTriangle(const Ray& ray, const Vec3& a, const Vec3& b,
                              const Vec3& c, float t_max, Hit& hit) {
  Vec3 normal = cross(b - a, c - a);
  float denominator = dot(normal, ray.direction);
  float scale = dot(normal, normal) * dot(ray.direction, ray.direction);
  if (!(denominator * denominator > 1e-12f * scale)) return false;
  float t = (dot(normal, a) - dot(normal, ray.origin)) / denominator;
  if (!(t >= 0 && t <= t_max)) return false;
  Vec3 p = ray.at(t);
  if (dot(normal, cross(b - a, p - a)) < 0) return false;
  Vec3 opposite_a = cross(c - b, p - b);
  if (dot(normal, opposite_a) < 0) return false;
  Vec3 opposite_b = cross(a - c, p - c);
  if (dot(normal, opposite_b) < 0) return false;
  float squared_area = dot(normal, normal);
  hit.t = t;
  hit.u = std::sqrt(dot(opposite_a, opposite_a) / squared_area);
  hit.v = std::sqrt(dot(opposite_b, opposite_b) / squared_area);
  return true;
}

}  // namespace kdtrace
