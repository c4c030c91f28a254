#pragma once
// A triangle's three corners in SSE registers, x, y and z in the first
// three lanes of each, for the passes over many triangles that work a
// triangle at a time (their bounds, the slabs around the scene), and
// boxes as pairs of such registers.

#include "geometry/bounds3.h"
#include "geometry/vec3.h"

#include <immintrin.h>

#include <array>
#include <limits>

namespace kdtrace {

struct CornerRegisters {
  __m128 corner[3];
  // Every coordinate finite: v - v is 0 for each (NaN for NaN and the
  // infinities). The fourth lanes together hold the coordinates the first
  // three lanes miss, so all nine are checked.
  bool finite;
};

// Four floats from each corner's x; the last corner's from the one
// before's z, shuffled, so as not to read beyond the triangle.
inline CornerRegisters loadCorners(const std::array<Vec3, 3>& corners) {
  static_assert(sizeof(Vec3) == 3 * sizeof(float), "a triangle's nine coordinates lie in a row");
  CornerRegisters r;
  r.corner[0] = _mm_loadu_ps(&corners[0].x);
  r.corner[1] = _mm_loadu_ps(&corners[1].x);
  const __m128 from_z = _mm_loadu_ps(&corners[1].z);
  r.corner[2] = _mm_shuffle_ps(from_z, from_z, _MM_SHUFFLE(0, 3, 2, 1));
  __m128 zero_if_finite = _mm_setzero_ps();
  for (const __m128 c : r.corner) zero_if_finite = _mm_add_ps(zero_if_finite, _mm_sub_ps(c, c));
  r.finite = _mm_movemask_ps(_mm_cmpeq_ps(zero_if_finite, _mm_setzero_ps())) == 15;
  return r;
}

// The triangle's box, lo and hi in the first three lanes, as
// TriangleSoup::bounds makes it: min and max corner by corner, in the
// order Bounds3::extend takes them (min and max give their second operand
// for equal values, so that of -0 and 0 the first stays, as with extend's
// <).
inline void cornerBounds(const CornerRegisters& r, __m128& lo, __m128& hi) {
  lo = _mm_min_ps(r.corner[2], _mm_min_ps(r.corner[1], r.corner[0]));
  hi = _mm_max_ps(r.corner[2], _mm_max_ps(r.corner[1], r.corner[0]));
}

// The box (lo, hi) extended by a non-empty box, as Bounds3::extend does:
// by its lower corner, then its upper one.
inline void extendBy(__m128& lo, __m128& hi, __m128 other_lo, __m128 other_hi) {
  lo = _mm_min_ps(other_hi, _mm_min_ps(other_lo, lo));
  hi = _mm_max_ps(other_hi, _mm_max_ps(other_lo, hi));
}

// The box of lanes (lo, hi): empty for the empty one (infinities the
// wrong way round), as Bounds3() is.
inline Bounds3 toBounds(__m128 lo, __m128 hi) {
  alignas(16) float l[4], h[4];
  _mm_store_ps(l, lo);
  _mm_store_ps(h, hi);
  return Bounds3(Vec3(l[0], l[1], l[2]), Vec3(h[0], h[1], h[2]));
}

// The empty box as lanes: (infinity, -infinity).
inline void emptyBounds(__m128& lo, __m128& hi) {
  lo = _mm_set1_ps(std::numeric_limits<float>::infinity());
  hi = _mm_sub_ps(_mm_setzero_ps(), lo);
}

}  // namespace kdtrace
