#pragma once
// The six slabs of the face diagonals around a scene's triangles: between
// the lowest and highest value of n . (p - centre) over the corners p, for
// n = (1, 1, 0), (1, -1, 0), (1, 0, 1), (1, 0, -1), (0, 1, 1), (0, 1, -1).
// With the scene's box they bound it as an 18-DOP, which hugs a rounded
// object, such as the teapot, far more closely than the box: about 38 % of
// the camera's rays that enter the teapots' boxes but miss the teapots
// also miss these slabs, and one eight-lane test of them costs less than a
// single step down the tree such a ray would otherwise walk.
//
// The test rejects a ray only when no triangle test could hit along it.
// The slabs are widened by a margin of 2^-16 of the scene's and the
// origin's size, measured from the centre (|p - centre|, with the 1-norm):
// many times what the subtraction from the centre, the points along the
// ray and the directions' sums round by, and as much as a leaf cluster's
// boxes are widened by (32 units in the last place of t). A NaN anywhere
// makes every comparison false: it never rejects a ray.

#include "geometry/bounds3.h"
#include "geometry/ray.h"
#include "geometry/simd_lanes.h"

#include <immintrin.h>

#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace kdtrace {

class DiagonalSlabs {
public:
  // The margin, relative to the scene's and the origin's size.
  static constexpr float kMargin = 1.0f / 65536;

  // No slabs: rejects no ray.
  DiagonalSlabs() { clear(); }

  // Around these triangles' corners, measured from the centre of box,
  // which holds every finite one. A triangle with a NaN or infinite
  // coordinate is passed over: no test hits it (TriangleSoup::isNonFinite).
  // A box as wide as the float range (whose corners' offsets from its
  // centre could overflow), or one without a triangle, leaves no slabs.
  DiagonalSlabs(const std::vector<std::array<Vec3, 3>>& corners, const Bounds3& box);

  bool usable() const { return usable_; }

  // Whether the ray misses the slabs, for certain, over [t_enter, t_exit]
  // (its interval in the scene's box): whether, for one of the slabs, the
  // ray's points at t_enter and t_exit both lie beyond the same side (n . p
  // is linear along the ray). Missing the slabs only together, each over a
  // different part of the interval, is left to the tree: it is rare, 38.2 %
  // of the teapot's misses inside the box against 37.1 % missing one slab,
  // and would take six divisions.
  [[gnu::always_inline]] bool missedBy(const Ray& ray, float t_enter, float t_exit) const {
    if (!usable_) return false;
    const Vec3 o = ray.origin - centre_;
    const Lanes8 enter = along(o + ray.direction * t_enter), exit = along(o + ray.direction * t_exit);
    const Lanes8 margin = Lanes8::broadcast(kMargin * (std::abs(o.x) + std::abs(o.y) + std::abs(o.z)));
    const Lanes8 lo = Lanes8::load(lo_.data()) - margin, hi = Lanes8::load(hi_.data()) + margin;
    const Lanes8 below = greater(lo, enter) & greater(lo, exit);
    const Lanes8 above = greater(enter, hi) & greater(exit, hi);
    return (below | above).mask() != 0;
  }

private:
  // The six sums n . v in lanes 0 to 5 (lanes 6 and 7, zero, lie within
  // their infinite bounds). Each lane is one rounding of an exact sum.
  static Lanes8 along(const Vec3& v) {
    const __m256 xyz = _mm256_set_ps(0, v.z, v.y, v.x, 0, v.z, v.y, v.x);
    const __m256 first = _mm256_permutevar_ps(xyz, _mm256_set_epi32(3, 3, 1, 1, 0, 0, 0, 0));
    const __m256 second = _mm256_permutevar_ps(xyz, _mm256_set_epi32(3, 3, 2, 2, 2, 2, 1, 1));
    const __m256 sign = _mm256_set_ps(0, 0, -1, 1, -1, 1, -1, 1);
    return {_mm256_add_ps(first, _mm256_mul_ps(sign, second))};
  }

  void clear() {
    lo_.fill(-std::numeric_limits<float>::infinity());
    hi_.fill(std::numeric_limits<float>::infinity());
  }

  Vec3 centre_{0, 0, 0};
  alignas(32) std::array<float, 8> lo_, hi_;
  bool usable_ = false;
};

}  // namespace kdtrace
