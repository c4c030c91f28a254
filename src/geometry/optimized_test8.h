#pragma once
// The course's optimised ray/triangle test for eight rays at once (AVX),
// step for step the arithmetic of OptimizedTest, without fused
// multiply-adds: each lane gives bit for bit the single ray's answer.

#include "geometry/ray.h"

#include <immintrin.h>

namespace kdtrace {

// Eight rays, structure of arrays.
struct Ray8 {
  __m256 ox, oy, oz, dx, dy, dz;
};

namespace optimized_test8 {

struct Vec8 {
  __m256 x, y, z;
};

inline __m256 dot(const Vec8& a, const Vec8& b) {
  return _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(a.x, b.x), _mm256_mul_ps(a.y, b.y)), _mm256_mul_ps(a.z, b.z));
}

// A triangle's vector, the same in every lane.
inline Vec8 broadcast(const Vec3& v) { return {_mm256_set1_ps(v.x), _mm256_set1_ps(v.y), _mm256_set1_ps(v.z)}; }

inline Vec8 minus(const Vec8& a, const Vec8& b) {
  return {_mm256_sub_ps(a.x, b.x), _mm256_sub_ps(a.y, b.y), _mm256_sub_ps(a.z, b.z)};
}

inline Vec8 cross(const Vec8& a, const Vec8& b) {
  return {_mm256_sub_ps(_mm256_mul_ps(a.y, b.z), _mm256_mul_ps(a.z, b.y)),
          _mm256_sub_ps(_mm256_mul_ps(a.z, b.x), _mm256_mul_ps(a.x, b.z)),
          _mm256_sub_ps(_mm256_mul_ps(a.x, b.y), _mm256_mul_ps(a.y, b.x))};
}

}  // namespace optimized_test8

// The lanes where the ray meets the triangle (a, b, c) at 0 <= t <= t_max,
// as a mask; t, u, v hold their answers.
inline __m256 intersectOptimized8(const Ray8& ray, const Vec3& a, const Vec3& b, const Vec3& c, __m256 t_max,
                                  __m256& t, __m256& u, __m256& v) {
  using namespace optimized_test8;
  const Vec3 n3 = kdtrace::cross(b - a, c - a);
  const Vec8 normal = broadcast(n3);
  const Vec8 origin{ray.ox, ray.oy, ray.oz}, direction{ray.dx, ray.dy, ray.dz};
  const __m256 denominator = dot(normal, direction);
  const __m256 scale = _mm256_mul_ps(_mm256_set1_ps(kdtrace::dot(n3, n3)), dot(direction, direction));
  __m256 mask = _mm256_cmp_ps(_mm256_mul_ps(denominator, denominator),
                              _mm256_mul_ps(_mm256_set1_ps(1e-12f), scale), _CMP_GT_OQ);
  t = _mm256_div_ps(_mm256_sub_ps(_mm256_set1_ps(kdtrace::dot(n3, a)), dot(normal, origin)), denominator);
  mask = _mm256_and_ps(mask, _mm256_cmp_ps(t, _mm256_setzero_ps(), _CMP_GE_OQ));
  mask = _mm256_and_ps(mask, _mm256_cmp_ps(t, t_max, _CMP_LE_OQ));
  u = v = _mm256_setzero_ps();
  if (_mm256_movemask_ps(mask) == 0) return mask;
  const Vec8 p{_mm256_add_ps(ray.ox, _mm256_mul_ps(ray.dx, t)), _mm256_add_ps(ray.oy, _mm256_mul_ps(ray.dy, t)),
               _mm256_add_ps(ray.oz, _mm256_mul_ps(ray.dz, t))};
  const Vec8 A = broadcast(a), B = broadcast(b), C = broadcast(c);
  const __m256 zero = _mm256_setzero_ps();
  // Rejected only when the edge function is below zero (NaN passes, as in
  // the single-ray test).
  mask = _mm256_and_ps(mask, _mm256_cmp_ps(dot(normal, cross(broadcast(b - a), minus(p, A))), zero, _CMP_NLT_UQ));
  const Vec8 opposite_a = cross(broadcast(c - b), minus(p, B));
  mask = _mm256_and_ps(mask, _mm256_cmp_ps(dot(normal, opposite_a), zero, _CMP_NLT_UQ));
  const Vec8 opposite_b = cross(broadcast(a - c), minus(p, C));
  mask = _mm256_and_ps(mask, _mm256_cmp_ps(dot(normal, opposite_b), zero, _CMP_NLT_UQ));
  const __m256 squared_area = _mm256_set1_ps(kdtrace::dot(n3, n3));
  u = _mm256_sqrt_ps(_mm256_div_ps(dot(opposite_a, opposite_a), squared_area));
  v = _mm256_sqrt_ps(_mm256_div_ps(dot(opposite_b, opposite_b), squared_area));
  return mask;
}

}  // namespace kdtrace
