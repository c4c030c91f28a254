#include "geometry/diagonal_slabs.h"

#include "geometry/corner_registers.h"

#include <algorithm>

namespace kdtrace {

// Each corner's six sums in two SSE registers, (x + y, x + z, y + z) and
// the differences, their bounds kept lane by lane. The sums are rounded,
// by far less than the margin; the bounds are widened by the margin and
// rounded outwards.
DiagonalSlabs::DiagonalSlabs(const std::vector<std::array<Vec3, 3>>& corners, const Bounds3& box)
    : centre_(box.lo * 0.5f + box.hi * 0.5f) {
  clear();
  const Vec3 extent = box.extent();
  if (!(std::isfinite(extent.x) && std::isfinite(extent.y) && std::isfinite(extent.z))) return;
  const __m128 centre = _mm_setr_ps(centre_.x, centre_.y, centre_.z, 0);
  __m128 sums_lo, sums_hi, differences_lo, differences_hi;
  emptyBounds(sums_lo, sums_hi);
  emptyBounds(differences_lo, differences_hi);
  const auto extend = [&](__m128 p) {
    // (x, x, y) with (y, z, z) of p - centre: the sums x + y, x + z,
    // y + z and their differences.
    const __m128 v = _mm_sub_ps(p, centre);
    const __m128 first = _mm_shuffle_ps(v, v, _MM_SHUFFLE(0, 1, 0, 0));
    const __m128 second = _mm_shuffle_ps(v, v, _MM_SHUFFLE(0, 2, 2, 1));
    const __m128 sum = _mm_add_ps(first, second), difference = _mm_sub_ps(first, second);
    sums_lo = _mm_min_ps(sums_lo, sum);
    sums_hi = _mm_max_ps(sums_hi, sum);
    differences_lo = _mm_min_ps(differences_lo, difference);
    differences_hi = _mm_max_ps(differences_hi, difference);
  };
  for (const auto& triangle : corners) {
    const CornerRegisters r = loadCorners(triangle);
    if (!r.finite) continue;
    for (const __m128 p : r.corner) extend(p);
  }
  alignas(16) float lo[2][4], hi[2][4];
  _mm_store_ps(lo[0], sums_lo);
  _mm_store_ps(lo[1], differences_lo);
  _mm_store_ps(hi[0], sums_hi);
  _mm_store_ps(hi[1], differences_hi);
  // Slab k is pair k / 2's sum (k even) or difference (k odd), as along()
  // lays them out. |x| + |y| + |z| is at most half the sum of the largest
  // |x +- y|, |x +- z| and |y +- z|: the margin's part for the scene.
  const auto bound = [](const float (&v)[2][4], int k) { return v[k % 2][k / 2]; };
  float largest = 0;
  for (int k = 0; k < 6; ++k) largest = std::max({largest, std::abs(bound(lo, k)), std::abs(bound(hi, k))});
  const float margin = kMargin * 1.5f * largest;
  if (!(lo[0][0] <= hi[0][0])) return;
  for (int k = 0; k < 6; ++k) {
    lo_[k] = std::nextafter(bound(lo, k) - margin, -std::numeric_limits<float>::infinity());
    hi_[k] = std::nextafter(bound(hi, k) + margin, std::numeric_limits<float>::infinity());
  }
  usable_ = true;
}

}  // namespace kdtrace
