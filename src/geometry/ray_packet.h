#pragma once
// A packet of rays, structure of arrays: one lane per ray.

#include "geometry/ray.h"
#include "geometry/simd_lanes.h"

#include <array>
#include <type_traits>

namespace kdtrace {

template <typename Lanes>
struct RayPacket {
  Lanes ox, oy, oz, dx, dy, dz;
};

// The packet of the rays *rays[0], ..., *rays[3], lane i from *rays[i], by a
// transposition in registers. Writing the lanes float by float to memory
// and loading them as vectors would be slower: a load wider than the stores
// before it cannot take their data on the way, and waits for them to reach
// the cache. Each ray is read as two rows of four floats, (ox oy oz dx) and
// (oz dx dy dz), both within its 24 bytes.
inline RayPacket<Lanes4> gatherRays(const std::array<const Ray*, 4>& rays) {
  static_assert(std::is_standard_layout<Ray>::value && sizeof(Ray) == 6 * sizeof(float), "a ray is six floats");
  const auto row = [&](int ray, int first) { return _mm_loadu_ps(reinterpret_cast<const float*>(rays[ray]) + first); };
  const __m128 head0 = row(0, 0), head1 = row(1, 0), head2 = row(2, 0), head3 = row(3, 0);  // (ox oy oz dx)
  const __m128 rest0 = row(0, 2), rest1 = row(1, 2), rest2 = row(2, 2), rest3 = row(3, 2);  // (oz dx dy dz)
  // Pairs of rays interleaved: (ox0 ox1 oy0 oy1), (oz0 oz1 dx0 dx1), (dy0 dy1 dz0 dz1), ...
  const __m128 low01 = _mm_unpacklo_ps(head0, head1), low23 = _mm_unpacklo_ps(head2, head3);
  const __m128 high01 = _mm_unpackhi_ps(head0, head1), high23 = _mm_unpackhi_ps(head2, head3);
  const __m128 tail01 = _mm_unpackhi_ps(rest0, rest1), tail23 = _mm_unpackhi_ps(rest2, rest3);
  return {{_mm_movelh_ps(low01, low23)},  {_mm_movehl_ps(low23, low01)},  {_mm_movelh_ps(high01, high23)},
          {_mm_movehl_ps(high23, high01)}, {_mm_movelh_ps(tail01, tail23)}, {_mm_movehl_ps(tail23, tail01)}};
}

// Eight rays as two packets of four put side by side.
inline RayPacket<Lanes8> gatherRays(const std::array<const Ray*, 8>& rays) {
  const RayPacket<Lanes4> low = gatherRays(std::array<const Ray*, 4>{rays[0], rays[1], rays[2], rays[3]});
  const RayPacket<Lanes4> high = gatherRays(std::array<const Ray*, 4>{rays[4], rays[5], rays[6], rays[7]});
  const auto join = [](Lanes4 a, Lanes4 b) { return Lanes8{_mm256_set_m128(b.v, a.v)}; };
  return {join(low.ox, high.ox), join(low.oy, high.oy), join(low.oz, high.oz),
          join(low.dx, high.dx), join(low.dy, high.dy), join(low.dz, high.dz)};
}

}  // namespace kdtrace
