#pragma once
// The binned SAH (KdTreeOptions::binned_above): a node's references
// counted into bins over its box, and the cheapest split at a boundary
// between bins.

#include "accel/kd/kd_options.h"
#include "accel/kd/sah_split.h"
#include "geometry/bounds3.h"
#include "geometry/vec3.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <immintrin.h>

namespace kdtrace {

// The binned SAH: each reference's box counted where it begins and where
// it ends among bins per axis over the node's box, and the cost of a split
// at each boundary between bins, with the triangles beginning in the bins
// before it below and those ending in the bins after it above. A triangle
// ending exactly at a boundary counts on both sides, which errs towards the
// cost of the split, never below it. A node has a bin for every two
// references, at most kMaxBins: costing the boundaries should not take
// longer than counting the references.
class BinCounts {
public:
  static constexpr std::size_t kMaxBins = 1024;

  static std::size_t binsFor(std::size_t count) { return std::min(kMaxBins, std::max<std::size_t>(count / 2, 2)); }
  std::size_t bins() const { return bins_; }

  // Empties the bins and lays them over a node's box, as many as count
  // references have.
  void reset(const Bounds3& box, std::size_t count) {
    bins_ = binsFor(count);
    added_ = 0;
    counts_.assign(12 * bins_, 0);
    for (int axis = 0; axis < 3; ++axis) {
      const float extent = box.hi[axis] - box.lo[axis];
      scale_[axis] = extent > 0 ? static_cast<float>(bins_) / extent : 0;
    }
    low_origin_ = _mm_setr_ps(box.lo.x, box.lo.y, box.lo.z, 0);
    high_origin_ = _mm_setr_ps(0, box.lo.x, box.lo.y, box.lo.z);
    low_scale_ = _mm_setr_ps(scale_.x, scale_.y, scale_.z, 0);
    high_scale_ = _mm_setr_ps(0, scale_.x, scale_.y, scale_.z);
    last_bin_ = _mm_set1_ps(static_cast<float>(bins_ - 1));
    const auto b32 = static_cast<std::int32_t>(bins_);
    low_offset_ = _mm_setr_epi32(0, b32, 2 * b32, 0);
    high_offset_ = _mm_setr_epi32(0, 3 * b32, 4 * b32, 5 * b32);
  }

  // Counts a reference's box. References are counted alternately in two
  // copies of the bins: neighbouring triangles mostly fall into the same
  // bins, and one copy would make each count wait for the one before. A
  // box's six bins are worked out at once, in two SSE registers: its lower
  // corner (x, y, z, and the upper x, unused) and its upper corner (the
  // lower z, unused, and x, y, z), each loaded from within the box. The bin
  // is the scalar formula's lane by lane: the offset over the bin width,
  // clamped so that rounding, and NaN from an extent beyond the float
  // range, stay in the bins (max gives its second operand, 0, for NaN),
  // truncated. Ends count 3 * bins after the starts.
  void add(const Bounds3& b) {
    static_assert(sizeof(Vec3) == 3 * sizeof(float) && offsetof(Bounds3, hi) == sizeof(Vec3),
                  "a box's six bounds lie in a row");
    std::uint32_t* counts = counts_.data() + (added_++ & 1) * 6 * bins_;
    alignas(16) std::uint32_t low[4], high[4];
    _mm_store_si128(reinterpret_cast<__m128i*>(low), binsOf(&b.lo.x, low_origin_, low_scale_, low_offset_));
    _mm_store_si128(reinterpret_cast<__m128i*>(high), binsOf(&b.lo.z, high_origin_, high_scale_, high_offset_));
    ++counts[low[0]], ++counts[low[1]], ++counts[low[2]];
    ++counts[high[1]], ++counts[high[2]], ++counts[high[3]];
  }

  // The cheapest split at a boundary, of count references counted over
  // box: the counts on either side of each boundary summed first, then all
  // boundaries costed in one loop that the compiler turns into SIMD, as
  // the sweep does, the first of equals taken.
  Split bestSplit(const KdTreeOptions& options, const Bounds3& box, std::size_t count) {
    for (std::size_t k = 0; k < 6 * bins_; ++k) counts_[k] += counts_[6 * bins_ + k];
    below_.resize(bins_);
    above_.resize(bins_);
    positions_.resize(bins_);
    costs_.resize(bins_);
    Split best;
    for (int axis = 0; axis < 3; ++axis) {
      if (!(scale_[axis] > 0)) continue;
      sumSides(axis, count);
      const float lo = box.lo[axis], hi = box.hi[axis], extent = hi - lo;
      const float n = static_cast<float>(bins_);
      // Boundary k lies k bins of the extent in: extent * k / n, unless the
      // box is so wide (beyond about 1e35) that extent * n overflows; then
      // the bins' fraction is taken first.
      float* positions = positions_.data();
      if (std::isfinite(extent * n)) {
        for (std::size_t k = 1; k < bins_; ++k) positions[k] = lo + extent * static_cast<float>(k) / n;
      } else {
        for (std::size_t k = 1; k < bins_; ++k) positions[k] = lo + extent * (static_cast<float>(k) / n);
      }
      // The boundaries inside the box, a run of them (the positions are in
      // order: each step of the formula rounds monotonically).
      std::size_t first = 1, end = bins_;
      while (first < end && !(lo < positions[first])) ++first;
      while (end > first && !(positions[end - 1] < hi)) --end;
      const SplitCost cost(options, box, axis, count);
      const std::int32_t* below = below_.data();
      const std::int32_t* above = above_.data();
      float* costs = costs_.data();
      for (std::size_t k = first; k < end; ++k) costs[k] = cost(positions[k], below[k], above[k]);
      const std::size_t k = first + firstCheapest(costs + first, costs + end, best.cost);
      if (k < end)
        best = {axis, positions[k], true, costs[k], static_cast<std::size_t>(below[k]), static_cast<std::size_t>(above[k])};
    }
    return best;
  }

private:
  // The triangles below and above each boundary of an axis: those
  // beginning in the bins before it, and all but those ending there.
  void sumSides(int axis, std::size_t count) {
    const std::uint32_t* begins = counts_.data() + axis * bins_;
    const std::uint32_t* ends = counts_.data() + (3 + axis) * bins_;
    std::int32_t below = 0, above = static_cast<std::int32_t>(count);
    for (std::size_t k = 1; k < bins_; ++k) {
      below += static_cast<std::int32_t>(begins[k - 1]);
      above -= static_cast<std::int32_t>(ends[k - 1]);
      below_[k] = below;
      above_[k] = above;
    }
  }

  __m128i binsOf(const float* corner, __m128 origin, __m128 scale, __m128i offset) const {
    const __m128 t = _mm_mul_ps(_mm_sub_ps(_mm_loadu_ps(corner), origin), scale);
    return _mm_add_epi32(_mm_cvttps_epi32(_mm_min_ps(_mm_max_ps(t, _mm_setzero_ps()), last_bin_)), offset);
  }

  std::size_t bins_ = 0;
  std::size_t added_ = 0;
  Vec3 scale_;
  __m128 low_origin_, high_origin_, low_scale_, high_scale_, last_bin_;
  __m128i low_offset_, high_offset_;
  // Per copy, the begins of each axis, then the ends.
  std::vector<std::uint32_t> counts_;
  // Per boundary k of an axis, the triangles below and above it, its
  // position and the cost of a split there.
  std::vector<std::int32_t> below_, above_;
  std::vector<float> positions_, costs_;
};

}  // namespace kdtrace
