#pragma once
// A vector with a lanes type for components (simd_lanes.h): one vector per
// lane, so that packet and block tests write vector arithmetic once for
// any width. The operations keep Vec3's order of operations, so that each
// lane computes what the scalar code computes, bit for bit.

#include "geometry/simd_lanes.h"
#include "geometry/vec3.h"

namespace kdtrace {

template <typename Lanes>
struct LaneVector {
  Lanes x, y, z;
};

template <typename Lanes>
Lanes dot(const LaneVector<Lanes>& a, const LaneVector<Lanes>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

template <typename Lanes>
LaneVector<Lanes> cross(const LaneVector<Lanes>& a, const LaneVector<Lanes>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// dot and cross with their products fused into the sums (multiplyAdd,
// simd_lanes.h): fewer instructions, and one rounding fewer a term where
// the processor fuses. Not Vec3's arithmetic: for tests written only once,
// in lanes (moller_trumbore_test.h).
template <typename Lanes>
Lanes fusedDot(const LaneVector<Lanes>& a, const LaneVector<Lanes>& b) {
  return multiplyAdd(a.z, b.z, multiplyAdd(a.y, b.y, a.x * b.x));
}

template <typename Lanes>
LaneVector<Lanes> fusedCross(const LaneVector<Lanes>& a, const LaneVector<Lanes>& b) {
  return {multiplySubtract(a.y, b.z, a.z * b.y), multiplySubtract(a.z, b.x, a.x * b.z),
          multiplySubtract(a.x, b.y, a.y * b.x)};
}

template <typename Lanes>
LaneVector<Lanes> minus(const LaneVector<Lanes>& a, const LaneVector<Lanes>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}

// The same vector in every lane.
template <typename Lanes>
LaneVector<Lanes> broadcast(const Vec3& v) {
  return {Lanes::broadcast(v.x), Lanes::broadcast(v.y), Lanes::broadcast(v.z)};
}

}  // namespace kdtrace
