#pragma once
// The ray/triangle test of Möller and Trumbore, "Fast, minimum storage
// ray/triangle intersection" (1997): the hit point's barycentric
// coordinates and t by Cramer's rule from the triangle's two edges at its
// first corner, with one division and no square root. With the edges
// computed once and stored (triangle_block.h) a test costs a few dozen
// multiplications; the engine's leaves test four or eight triangles at
// once that way. The arithmetic is written out once, for one lane or
// several, so that both give bit for bit the same answers.

#include "geometry/lane_vector.h"
#include "geometry/ray.h"
#include "geometry/ray_packet.h"
#include "geometry/simd_lanes.h"

namespace kdtrace {
namespace moller_trumbore {

// A ray's origin and direction in every lane.
template <typename Lanes>
struct RayLanes {
  LaneVector<Lanes> origin, direction;
};

// The test for the triangles in the lanes (corner a, edges e1 = b - a and
// e2 = c - a): t and the weights of b (u) and c (v). A lane hits where
// u, v >= 0, u + v <= 1 and 0 <= t <= t_max. No test of the determinant
// is needed: a zero one makes u or v infinite or NaN, which fail them.
// Always inlined: where GCC judged a caller too large it called the test,
// passing eight-wide lanes and results through memory (a test program's
// packets of eight took a third more instructions so).
template <typename Lanes>
[[gnu::always_inline]] inline auto intersect(const RayLanes<Lanes>& ray, const LaneVector<Lanes>& a,
                                             const LaneVector<Lanes>& e1, const LaneVector<Lanes>& e2, Lanes t_max,
                                             Lanes& t, Lanes& u, Lanes& v) {
  const LaneVector<Lanes> p = fusedCross(ray.direction, e2);
  const Lanes inverse_determinant = Lanes::broadcast(1) / fusedDot(e1, p);
  const LaneVector<Lanes> s = minus(ray.origin, a);
  const LaneVector<Lanes> q = fusedCross(s, e1);
  u = fusedDot(s, p) * inverse_determinant;
  v = fusedDot(ray.direction, q) * inverse_determinant;
  t = fusedDot(e2, q) * inverse_determinant;
  const Lanes zero = Lanes::zero();
  return greaterEqual(u, zero) & greaterEqual(v, zero) & lessEqual(u + v, Lanes::broadcast(1)) &
         greaterEqual(t, zero) & lessEqual(t, t_max);
}

}  // namespace moller_trumbore

// The test in the engine's Test interface (triangle_tests.h): the edges
// from the corners, u and v turned into the weights of a and b.
struct MollerTrumboreTest {
  // Nothing to prepare but the ray: broadcast to a block's lanes where a
  // block is tested, a load per component, as cheap as loading lanes
  // broadcast beforehand, and free for the rays that meet no block.
  struct Prepared {
    Ray ray;

    template <typename Lanes>
    moller_trumbore::RayLanes<Lanes> lanes(Lanes) const {
      return {broadcast<Lanes>(ray.origin), broadcast<Lanes>(ray.direction)};
    }
  };

  static Prepared prepare(const Ray& ray) { return {ray}; }

  static bool intersect(const Prepared& ray, const Vec3& a, const Vec3& b, const Vec3& c, float t_max, Hit& hit) {
    Lanes1 t, u, v;
    if (!moller_trumbore::intersect(ray.lanes(Lanes1()), broadcast<Lanes1>(a), broadcast<Lanes1>(b - a),
                                    broadcast<Lanes1>(c - a), Lanes1{t_max}, t, u, v))
      return false;
    hit = hitFrom(t.v, u.v, v.v);
    return true;
  }

  // The hit with the weights of a and b, from the test's of b and c.
  static Hit hitFrom(float t, float u, float v) { return {t, 1 - u - v, u}; }
};

// The test for a packet of rays against one triangle (corner a, edges e1 =
// b - a, e2 = c - a), lane for lane the single ray's: the lanes that hit as
// a mask, with t and the weights of a (u) and b (v). Always inlined, as
// intersect is.
template <typename Lanes>
[[gnu::always_inline]] inline Lanes intersectMollerTrumborePacket(const RayPacket<Lanes>& ray, const Vec3& a,
                                                                  const Vec3& e1, const Vec3& e2, Lanes t_max, Lanes& t,
                                                                  Lanes& u, Lanes& v) {
  const moller_trumbore::RayLanes<Lanes> lanes{{ray.ox, ray.oy, ray.oz}, {ray.dx, ray.dy, ray.dz}};
  Lanes weight_b, weight_c;
  const Lanes mask =
      moller_trumbore::intersect(lanes, broadcast<Lanes>(a), broadcast<Lanes>(e1), broadcast<Lanes>(e2), t_max, t, weight_b,
                                 weight_c);
  u = Lanes::broadcast(1) - weight_b - weight_c;
  v = weight_b;
  return mask;
}

}  // namespace kdtrace
