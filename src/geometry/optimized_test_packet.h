#pragma once
// The course's optimised ray/triangle test for a packet of rays at once
// (four with SSE, eight with AVX), step for step the arithmetic of
// OptimizedTest, without fused multiply-adds: each lane gives bit for bit
// the single ray's answer.

#include "geometry/lane_vector.h"
#include "geometry/ray.h"
#include "geometry/ray_packet.h"

namespace kdtrace {

// The lanes where the ray meets the triangle (a, b, c) at 0 <= t <= t_max,
// as a mask; t, u, v hold their answers.
template <typename Lanes>
Lanes intersectOptimizedPacket(const RayPacket<Lanes>& ray, const Vec3& a, const Vec3& b, const Vec3& c,
                               Lanes t_max, Lanes& t, Lanes& u, Lanes& v) {
  using V = LaneVector<Lanes>;
  const Vec3 n3 = kdtrace::cross(b - a, c - a);
  const V normal = broadcast<Lanes>(n3);
  const V origin{ray.ox, ray.oy, ray.oz}, direction{ray.dx, ray.dy, ray.dz};
  const Lanes denominator = dot(normal, direction);
  const Lanes scale = Lanes::broadcast(kdtrace::dot(n3, n3)) * dot(direction, direction);
  Lanes mask = greater(denominator * denominator, Lanes::broadcast(1e-12f) * scale);
  t = (Lanes::broadcast(kdtrace::dot(n3, a)) - dot(normal, origin)) / denominator;
  mask = mask & greaterEqual(t, Lanes::zero());
  mask = mask & lessEqual(t, t_max);
  u = v = Lanes::zero();
  if (mask.mask() == 0) return mask;
  const V p{ray.ox + ray.dx * t, ray.oy + ray.dy * t, ray.oz + ray.dz * t};
  const Lanes zero = Lanes::zero();
  // Rejected only when the edge function is below zero (NaN passes, as in
  // the single-ray test).
  mask = mask & notLess(dot(normal, cross(broadcast<Lanes>(b - a), minus(p, broadcast<Lanes>(a)))), zero);
  const V opposite_a = cross(broadcast<Lanes>(c - b), minus(p, broadcast<Lanes>(b)));
  mask = mask & notLess(dot(normal, opposite_a), zero);
  const V opposite_b = cross(broadcast<Lanes>(a - c), minus(p, broadcast<Lanes>(c)));
  mask = mask & notLess(dot(normal, opposite_b), zero);
  const Lanes squared_area = Lanes::broadcast(kdtrace::dot(n3, n3));
  u = sqrt(dot(opposite_a, opposite_a) / squared_area);
  v = sqrt(dot(opposite_b, opposite_b) / squared_area);
  return mask;
}

}  // namespace kdtrace
