#pragma once
// Eight events of the SAH build at a time. The build's loops over a node's
// events (the sweep's tally in sah_positions.h; gathering a node's
// triangles and handing its events to its children in sah_builder.cpp)
// read eight events, take them apart into eight 32-bit lanes (position
// keys, types, triangles) and keep some of them by a mask, one bit per
// event. AVX2 has all of that but the step that packs the kept lanes
// together, made here from a permute and a table of lane orders; AVX-512
// (F and VL) does each step in one instruction, and scatters too
// (KDTRACE_EVENT_SCATTER), which AVX2 does lane by lane. Each loop has a
// scalar twin, which takes a list's last few events and the whole on
// other processors.

#include "accel/kd/sah_event.h"
#include "geometry/simd_lanes.h"

#include <array>
#include <cstddef>
#include <cstdint>

#include <immintrin.h>

#if defined(__AVX2__)
#define KDTRACE_EVENT_VECTORS 1
#else
#define KDTRACE_EVENT_VECTORS 0
#endif

#if defined(__AVX512F__) && defined(__AVX512VL__)
#define KDTRACE_EVENT_SCATTER 1
#else
#define KDTRACE_EVENT_SCATTER 0
#endif

#if KDTRACE_EVENT_VECTORS
namespace kdtrace {

// One bit per lane of eight, lane 0 the lowest.
using LaneMask = unsigned;

namespace lanes {

inline __m256i broadcast(std::uint32_t x) { return _mm256_set1_epi32(static_cast<int>(x)); }

inline LaneMask equal(__m256i a, __m256i b) {
#if KDTRACE_EVENT_SCATTER
  return _mm256_cmpeq_epi32_mask(a, b);
#else
  return static_cast<LaneMask>(_mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpeq_epi32(a, b))));
#endif
}

inline LaneMask notEqual(__m256i a, __m256i b) { return ~equal(a, b) & 0xffu; }

// Lanes where a is below b, as unsigned integers (AVX2 compares signed
// ones: flipping the sign bits of both orders them as unsigned).
inline LaneMask below(__m256i a, __m256i b) {
#if KDTRACE_EVENT_SCATTER
  return _mm256_cmplt_epu32_mask(a, b);
#else
  const __m256i sign = broadcast(0x80000000u);
  const __m256i is_below = _mm256_cmpgt_epi32(_mm256_xor_si256(b, sign), _mm256_xor_si256(a, sign));
  return static_cast<LaneMask>(_mm256_movemask_ps(_mm256_castsi256_ps(is_below)));
#endif
}

// Lanes where v has any of the bits set.
inline LaneMask anyOf(__m256i v, __m256i bits) {
#if KDTRACE_EVENT_SCATTER
  return _mm256_test_epi32_mask(v, bits);
#else
  return notEqual(_mm256_and_si256(v, bits), _mm256_setzero_si256());
#endif
}

inline std::size_t count(LaneMask m) { return static_cast<std::size_t>(__builtin_popcount(m)); }

// For each mask of eight lanes, the lanes it takes, lowest first, a byte
// each: the permute that packs them together.
constexpr std::array<std::uint64_t, 256> packingOrders() {
  std::array<std::uint64_t, 256> orders{};
  for (unsigned mask = 0; mask < 256; ++mask) {
    unsigned taken = 0;
    for (unsigned lane = 0; lane < 8; ++lane)
      if (mask >> lane & 1u) orders[mask] |= std::uint64_t(lane) << (8 * taken++);
  }
  return orders;
}
inline constexpr std::array<std::uint64_t, 256> kPackingOrders = packingOrders();

// The taken lanes of v packed into the lowest, in order; what lies above
// them is unspecified (callers store whole vectors and advance by the
// count taken).
inline __m256i pack(LaneMask taken, __m256i v) {
#if KDTRACE_EVENT_SCATTER
  return _mm256_maskz_compress_epi32(static_cast<__mmask8>(taken), v);
#else
  const __m128i order = _mm_cvtsi64_si128(static_cast<long long>(kPackingOrders[taken]));
  return _mm256_permutevar8x32_epi32(v, _mm256_cvtepu8_epi32(order));
#endif
}

// v's lanes moved up by N (1, 2 or 4), zeros coming in: the steps of a
// sum across the lanes.
template <int N>
inline __m256i shiftUp(__m256i v) {
  static_assert(N == 1 || N == 2 || N == 4, "lanes shift by 1, 2 or 4");
#if KDTRACE_EVENT_SCATTER
  return _mm256_alignr_epi32(v, _mm256_setzero_si256(), 8 - N);
#else
  // The low half moved into the high one, zeros below: the lanes that
  // cross the halves' border come from it.
  const __m256i carried = _mm256_permute2x128_si256(v, v, 0x08);
  if constexpr (N == 4) return carried;
  else return _mm256_alignr_epi8(v, carried, 16 - 4 * N);
#endif
}

// Every lane set to v's last.
inline __m256i lastLane(__m256i v) { return _mm256_permutevar8x32_epi32(v, broadcast(7)); }

// table[index] in each lane the mask takes (AVX-512 loads those alone and
// zeroes the others; AVX2 loads every lane, so every lane's index must be
// valid, as the triangles of events are).
inline __m256i gather(const std::uint32_t* table, __m256i index, LaneMask taken) {
  const auto* base = reinterpret_cast<const int*>(table);
#if KDTRACE_EVENT_SCATTER
  return _mm256_mmask_i32gather_epi32(_mm256_setzero_si256(), static_cast<__mmask8>(taken), index, base, 4);
#else
  static_cast<void>(taken);
  return _mm256_i32gather_epi32(base, index, 4);
#endif
}

// a in the lanes the mask takes, b in the others.
inline __m256i select(LaneMask mask, __m256i a, __m256i b) {
#if KDTRACE_EVENT_SCATTER
  return _mm256_mask_blend_epi32(static_cast<__mmask8>(mask), b, a);
#else
  return _mm256_blendv_epi8(b, a, _mm256_castps_si256(Lanes8::fromBits(static_cast<int>(mask)).v));
#endif
}

// table[index] = value in each lane the mask takes, lane after lane, so
// that of lanes with the same index the highest writes last. AVX2 has no
// scatter: every lane writes, the others to table[spare], a slot kept for
// them.
inline void scatter(std::uint32_t* table, __m256i index, __m256i value, LaneMask taken, std::uint32_t spare) {
#if KDTRACE_EVENT_SCATTER
  static_cast<void>(spare);
  _mm256_mask_i32scatter_epi32(table, static_cast<__mmask8>(taken), index, value, 4);
#else
  alignas(32) std::uint32_t indices[8], values[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(indices), select(taken, index, broadcast(spare)));
  _mm256_store_si256(reinterpret_cast<__m256i*>(values), value);
  for (int lane = 0; lane < 8; ++lane) table[indices[lane]] = values[lane];
#endif
}

}  // namespace lanes

// Eight events (64 bytes) and their parts in eight 32-bit lanes.
class EventLanes {
public:
#if KDTRACE_EVENT_SCATTER
  explicit EventLanes(const Event* first) : events_(_mm512_loadu_si512(first)) {}
#else
  explicit EventLanes(const Event* first)
      : first_(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(first))),
        second_(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(first + 4))) {}
#endif

  __m256i positionKeys() const { return highHalves(); }
  __m256i types() const { return _mm256_srli_epi32(lowHalves(), Event::kTypeShift); }
  __m256i triangles() const { return _mm256_and_si256(lowHalves(), lanes::broadcast(Event::kTriangleLimit - 1)); }

  // Stores the taken events packed together from out on, writing up to
  // eight events; returns how many were taken.
  std::size_t storeTaken(Event* out, LaneMask taken) const {
#if KDTRACE_EVENT_SCATTER
    _mm512_storeu_si512(out, _mm512_maskz_compress_epi64(static_cast<__mmask8>(taken), events_));
#else
    const LaneMask low = taken & 15u, high = taken >> 4;
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out), lanes::pack(bothHalves(low), first_));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + lanes::count(low)), lanes::pack(bothHalves(high), second_));
#endif
    return lanes::count(taken);
  }

private:
#if KDTRACE_EVENT_SCATTER
  // The zero-masked forms of the conversions: GCC 12 warns of the others'
  // undefined lanes.
  __m256i lowHalves() const { return _mm512_maskz_cvtepi64_epi32(0xff, events_); }
  __m256i highHalves() const { return _mm512_maskz_cvtepi64_epi32(0xff, _mm512_maskz_srli_epi64(0xff, events_, 32)); }

  __m512i events_;
#else
  // The low or high 32 bits of each event: shuffled out of both vectors
  // (events 0, 1, 4, 5 in the first half, 2, 3, 6, 7 in the second),
  // then put in order.
  template <int Order>
  __m256i halves() const {
    const __m256 mixed = _mm256_shuffle_ps(_mm256_castsi256_ps(first_), _mm256_castsi256_ps(second_), Order);
    return _mm256_permute4x64_epi64(_mm256_castps_si256(mixed), _MM_SHUFFLE(3, 1, 2, 0));
  }
  __m256i lowHalves() const { return halves<_MM_SHUFFLE(2, 0, 2, 0)>(); }
  __m256i highHalves() const { return halves<_MM_SHUFFLE(3, 1, 3, 1)>(); }
  // A mask of four events as one of their eight 32-bit halves.
  static LaneMask bothHalves(LaneMask events) {
    return ((events & 1u) | (events & 2u) << 1 | (events & 4u) << 2 | (events & 8u) << 3) * 3u;
  }

  __m256i first_, second_;  // events 0 to 3, 4 to 7
#endif
};

}  // namespace kdtrace
#endif
