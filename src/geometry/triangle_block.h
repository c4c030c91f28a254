#pragma once
// Four or eight triangles laid out for one SIMD test of a ray against all
// of them (Möller-Trumbore, SSE or AVX): each triangle's first corner and
// two edges, component by component, computed once when the tree is built.
// A lane left empty holds NaN corners, which no ray hits. Which triangle a
// lane holds the tree's triangle indices say, read only for a hit.

#include "geometry/moller_trumbore_test.h"

#include <array>
#include <cstdint>
#include <limits>
#include <type_traits>

namespace kdtrace {

template <typename LanesType>
struct alignas(alignof(LanesType)) TriangleBlock {
  using Lanes = LanesType;
  static constexpr int kWidth = Lanes::kWidth;

  // [component][lane], components x, y, z of e2, then of e1, then of a:
  // the order in which the test reads them (its first product needs e2, its
  // determinant e1, and a comes last), so that a block coming from memory
  // is read line after line upwards, as the processor's prefetcher follows
  // a stream. Laid out a, e1, e2, the test read the last lines first: on
  // the AMD EPYC (Zen 3) the 1.6 M teapot traced in 0.92 to 0.99 of the
  // time with this order, the dragon in 0.88 to 0.98 (the performance log,
  // stop 31).
  float e2[3][kWidth], e1[3][kWidth], a[3][kWidth];

  // Uninitialised, so that a tree's blocks are written once, by the thread
  // that fills them (makeLeafBlocks): clear() empties a block.
  TriangleBlock() = default;

  // Every lane empty.
  void clear() {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (int axis = 0; axis < 3; ++axis)
      for (int lane = 0; lane < kWidth; ++lane) a[axis][lane] = e1[axis][lane] = e2[axis][lane] = nan;
  }

  void set(int lane, const std::array<Vec3, 3>& corners) {
    const Vec3 edge1 = corners[1] - corners[0], edge2 = corners[2] - corners[0];
    for (int axis = 0; axis < 3; ++axis) {
      a[axis][lane] = corners[0][axis];
      e1[axis][lane] = edge1[axis];
      e2[axis][lane] = edge2[axis];
    }
  }

  // The lane's triangle as corner and edges.
  Vec3 corner(int lane) const { return {a[0][lane], a[1][lane], a[2][lane]}; }
  Vec3 edge1(int lane) const { return {e1[0][lane], e1[1][lane], e1[2][lane]}; }
  Vec3 edge2(int lane) const { return {e2[0][lane], e2[1][lane], e2[2][lane]}; }

  // The lanes (one bit each) whose triangle the ray meets at 0 <= t <=
  // t_max, with each lane's t and weights of b (u) and c (v).
  int intersect(const moller_trumbore::RayLanes<Lanes>& ray, float t_max, Lanes& t, Lanes& u, Lanes& v) const {
    return moller_trumbore::intersect(ray, load(a), load(e1), load(e2), Lanes::broadcast(t_max), t, u, v).mask();
  }

private:
  static LaneVector<Lanes> load(const float (&v)[3][kWidth]) {
    return {Lanes::load(v[0]), Lanes::load(v[1]), Lanes::load(v[2])};
  }
};

using TriangleBlock4 = TriangleBlock<Lanes4>;
using TriangleBlock8 = TriangleBlock<Lanes8>;
static_assert(sizeof(TriangleBlock4) == 144 && sizeof(TriangleBlock8) == 288, "36 bytes a triangle");
static_assert(std::is_trivially_default_constructible_v<TriangleBlock8>, "blocks are written once, when filled");

}  // namespace kdtrace
