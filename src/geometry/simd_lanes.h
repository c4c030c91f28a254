#pragma once
// Four (SSE) or eight (AVX) floats processed together, one per ray of a
// packet, with the few operations the packet code needs. Both types have
// the same interface, so that the packet test and traversal are written
// once for either width; Lanes1, one float with the arithmetic and two
// comparisons, lets a single ray's test run the same template.
// Comparisons give masks (all bits set in a lane where they hold) and keep
// IEEE semantics: ordered ones are false for NaN, notLess is true for it,
// as `!(a < b)` is in scalar code.
//
// multiplyAdd(a, b, c) is a * b + c and multiplySubtract(a, b, c) a * b - c,
// rounded once where the processor fuses them (FMA: each type's own) and
// twice where it cannot (one template for every type, below): each build
// rounds them alike in every width (Lanes1, one float, included), so that
// paths of different widths still agree to the bit. The compiler
// contracts nothing by itself (-ffp-contract=off).

#include <immintrin.h>

#include <cmath>

namespace kdtrace {

struct Lanes4 {
  static constexpr int kWidth = 4;
  __m128 v;

  static Lanes4 broadcast(float x) { return {_mm_set1_ps(x)}; }
  static Lanes4 zero() { return {_mm_setzero_ps()}; }
  static Lanes4 load(const float* p) { return {_mm_load_ps(p)}; }
  static Lanes4 loadUnaligned(const float* p) { return {_mm_loadu_ps(p)}; }
  // All bits set in lane i where bit i of bits is.
  static Lanes4 fromBits(int bits) {
    const __m128i lane_bits = _mm_setr_epi32(1, 2, 4, 8);
    return {_mm_castsi128_ps(_mm_cmpeq_epi32(_mm_and_si128(_mm_set1_epi32(bits), lane_bits), lane_bits))};
  }
  void store(float* p) const { _mm_store_ps(p, v); }
  int mask() const { return _mm_movemask_ps(v); }  // one bit per lane's sign

  friend Lanes4 operator+(Lanes4 a, Lanes4 b) { return {_mm_add_ps(a.v, b.v)}; }
  friend Lanes4 operator-(Lanes4 a, Lanes4 b) { return {_mm_sub_ps(a.v, b.v)}; }
  friend Lanes4 operator*(Lanes4 a, Lanes4 b) { return {_mm_mul_ps(a.v, b.v)}; }
  friend Lanes4 operator/(Lanes4 a, Lanes4 b) { return {_mm_div_ps(a.v, b.v)}; }
  friend Lanes4 operator&(Lanes4 a, Lanes4 b) { return {_mm_and_ps(a.v, b.v)}; }
  friend Lanes4 andNot(Lanes4 a, Lanes4 b) { return {_mm_andnot_ps(a.v, b.v)}; }  // ~a & b
  friend Lanes4 min(Lanes4 a, Lanes4 b) { return {_mm_min_ps(a.v, b.v)}; }
  friend Lanes4 max(Lanes4 a, Lanes4 b) { return {_mm_max_ps(a.v, b.v)}; }
  friend Lanes4 sqrt(Lanes4 a) { return {_mm_sqrt_ps(a.v)}; }
  friend Lanes4 lessEqual(Lanes4 a, Lanes4 b) { return {_mm_cmple_ps(a.v, b.v)}; }
  friend Lanes4 greater(Lanes4 a, Lanes4 b) { return {_mm_cmpgt_ps(a.v, b.v)}; }
  friend Lanes4 greaterEqual(Lanes4 a, Lanes4 b) { return {_mm_cmpge_ps(a.v, b.v)}; }
  friend Lanes4 notLess(Lanes4 a, Lanes4 b) { return {_mm_cmpnlt_ps(a.v, b.v)}; }
  // a where the mask is set, else b.
  friend Lanes4 select(Lanes4 mask, Lanes4 a, Lanes4 b) { return {_mm_blendv_ps(b.v, a.v, mask.v)}; }
#if defined(__FMA__)
  friend Lanes4 multiplyAdd(Lanes4 a, Lanes4 b, Lanes4 c) { return {_mm_fmadd_ps(a.v, b.v, c.v)}; }
  friend Lanes4 multiplySubtract(Lanes4 a, Lanes4 b, Lanes4 c) { return {_mm_fmsub_ps(a.v, b.v, c.v)}; }
#endif
};

struct Lanes8 {
  static constexpr int kWidth = 8;
  __m256 v;

  static Lanes8 broadcast(float x) { return {_mm256_set1_ps(x)}; }
  static Lanes8 zero() { return {_mm256_setzero_ps()}; }
  static Lanes8 load(const float* p) { return {_mm256_load_ps(p)}; }
  static Lanes8 loadUnaligned(const float* p) { return {_mm256_loadu_ps(p)}; }
  // With AVX2 one 256-bit integer comparison; AVX has none: two halves of
  // four lanes.
  static Lanes8 fromBits(int bits) {
#if defined(__AVX2__)
    const __m256i lane_bits = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
    return {_mm256_castsi256_ps(_mm256_cmpeq_epi32(_mm256_and_si256(_mm256_set1_epi32(bits), lane_bits), lane_bits))};
#else
    return {_mm256_set_m128(Lanes4::fromBits(bits >> 4).v, Lanes4::fromBits(bits).v)};
#endif
  }
  void store(float* p) const { _mm256_store_ps(p, v); }
  int mask() const { return _mm256_movemask_ps(v); }

  friend Lanes8 operator+(Lanes8 a, Lanes8 b) { return {_mm256_add_ps(a.v, b.v)}; }
  friend Lanes8 operator-(Lanes8 a, Lanes8 b) { return {_mm256_sub_ps(a.v, b.v)}; }
  friend Lanes8 operator*(Lanes8 a, Lanes8 b) { return {_mm256_mul_ps(a.v, b.v)}; }
  friend Lanes8 operator/(Lanes8 a, Lanes8 b) { return {_mm256_div_ps(a.v, b.v)}; }
  friend Lanes8 operator&(Lanes8 a, Lanes8 b) { return {_mm256_and_ps(a.v, b.v)}; }
  friend Lanes8 operator|(Lanes8 a, Lanes8 b) { return {_mm256_or_ps(a.v, b.v)}; }
  friend Lanes8 andNot(Lanes8 a, Lanes8 b) { return {_mm256_andnot_ps(a.v, b.v)}; }
  friend Lanes8 min(Lanes8 a, Lanes8 b) { return {_mm256_min_ps(a.v, b.v)}; }
  friend Lanes8 max(Lanes8 a, Lanes8 b) { return {_mm256_max_ps(a.v, b.v)}; }
  friend Lanes8 sqrt(Lanes8 a) { return {_mm256_sqrt_ps(a.v)}; }
  friend Lanes8 lessEqual(Lanes8 a, Lanes8 b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_LE_OQ)}; }
  friend Lanes8 greater(Lanes8 a, Lanes8 b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_GT_OQ)}; }
  friend Lanes8 greaterEqual(Lanes8 a, Lanes8 b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_GE_OQ)}; }
  friend Lanes8 notLess(Lanes8 a, Lanes8 b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_NLT_UQ)}; }
  friend Lanes8 select(Lanes8 mask, Lanes8 a, Lanes8 b) { return {_mm256_blendv_ps(b.v, a.v, mask.v)}; }
#if defined(__FMA__)
  friend Lanes8 multiplyAdd(Lanes8 a, Lanes8 b, Lanes8 c) { return {_mm256_fmadd_ps(a.v, b.v, c.v)}; }
  friend Lanes8 multiplySubtract(Lanes8 a, Lanes8 b, Lanes8 c) { return {_mm256_fmsub_ps(a.v, b.v, c.v)}; }
#endif
};

// One float as a lane type, so that the single-triangle test runs the same
// template as the blocks' and the packets'.
struct Lanes1 {
  float v;

  static Lanes1 broadcast(float x) { return {x}; }
  static Lanes1 zero() { return {0}; }

  friend Lanes1 operator+(Lanes1 a, Lanes1 b) { return {a.v + b.v}; }
  friend Lanes1 operator-(Lanes1 a, Lanes1 b) { return {a.v - b.v}; }
  friend Lanes1 operator*(Lanes1 a, Lanes1 b) { return {a.v * b.v}; }
  friend Lanes1 operator/(Lanes1 a, Lanes1 b) { return {a.v / b.v}; }
  // Fused exactly where Lanes4's and Lanes8's are (the unfused forms
  // below).
#if defined(__FMA__)
  friend Lanes1 multiplyAdd(Lanes1 a, Lanes1 b, Lanes1 c) { return {std::fma(a.v, b.v, c.v)}; }
  friend Lanes1 multiplySubtract(Lanes1 a, Lanes1 b, Lanes1 c) { return {std::fma(a.v, b.v, -c.v)}; }
#endif
};

// Lanes1's comparisons: a bool as a mask.
struct Mask1 {
  bool value;
  explicit operator bool() const { return value; }
  friend Mask1 operator&(Mask1 a, Mask1 b) { return {a.value && b.value}; }
};
inline Mask1 greaterEqual(Lanes1 a, Lanes1 b) { return {a.v >= b.v}; }
inline Mask1 lessEqual(Lanes1 a, Lanes1 b) { return {a.v <= b.v}; }

#if !defined(__FMA__)
// Without FMA, for every lane type alike: a product rounded, then a sum.
template <typename Lanes>
Lanes multiplyAdd(Lanes a, Lanes b, Lanes c) {
  return a * b + c;
}
template <typename Lanes>
Lanes multiplySubtract(Lanes a, Lanes b, Lanes c) {
  return a * b - c;
}
#endif

}  // namespace kdtrace
