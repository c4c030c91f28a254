#pragma once
// A triangle's three corners in SSE registers, x, y and z in the first
// three lanes of each, for the passes over a whole soup that work a
// triangle at a time (its bounds, the slabs around the scene).

#include "geometry/vec3.h"

#include <immintrin.h>

#include <array>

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

}  // namespace kdtrace
