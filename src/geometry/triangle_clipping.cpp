#include "geometry/triangle_clipping.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

namespace kdtrace {
namespace {

// A convex polygon: a triangle clipped by k planes has at most 3 + k corners.
struct Polygon {
  std::array<Vec3, 9> corners;
  int size = 0;
};

// Writes to out the part of the polygon on the side of the plane
// x[Axis] = position where sign * (x[Axis] - position) >= 0, and returns
// true; returns false, writing nothing, for a polygon wholly on that side: a
// straddler mostly crosses one or two of a cell's six planes. The axis is a
// constant, so that reading a corner's component is not a branch on it.
template <int Axis>
bool clip(const Polygon& polygon, float position, float sign, Polygon& out) {
  // Each corner's signed distance, worked out once: the test whether any
  // lies outside and the clipping loop (which reads each twice) share it.
  std::array<float, 9> distance;
  bool any_outside = false;
  for (int i = 0; i < polygon.size; ++i) {
    distance[i] = sign * (polygon.corners[i][Axis] - position);
    any_outside |= distance[i] < 0;
  }
  if (!any_outside) return false;
  out.size = 0;
  for (int i = 0; i < polygon.size; ++i) {
    const int j = i + 1 < polygon.size ? i + 1 : 0;
    const Vec3& p = polygon.corners[i];
    const Vec3& q = polygon.corners[j];
    const float dp = distance[i], dq = distance[j];
    if (dp >= 0) out.corners[out.size++] = p;
    if ((dp < 0 && dq > 0) || (dp > 0 && dq < 0)) {
      Vec3 crossing = p + (q - p) * (dp / (dp - dq));
      crossing[Axis] = position;  // exactly on the plane, whatever the rounding
      out.corners[out.size++] = crossing;
    }
  }
  return true;
}

// Clips the polygon to the box's slab on the axis, from one buffer into the
// other where a plane cuts it. Planes that the triangle's own bounds lie
// within are passed over while the polygon is still the triangle: clip()
// would find every corner inside them (most planes of most straddlers'
// boxes) and change nothing.
template <int Axis>
void clipToSlab(const Bounds3& box, const Bounds3& triangle_bounds, Polygon*& polygon, Polygon*& spare,
                bool& clipped) {
  const auto cut = [&](float position, float sign, bool triangle_inside) {
    if (!clipped && triangle_inside) return;
    if (clip<Axis>(*polygon, position, sign, *spare)) {
      std::swap(polygon, spare);
      clipped = true;
    }
  };
  cut(box.lo[Axis], 1, triangle_bounds.lo[Axis] >= box.lo[Axis]);
  cut(box.hi[Axis], -1, triangle_bounds.hi[Axis] <= box.hi[Axis]);
}

// The triangle clipped to the box, in one of the two buffers.
const Polygon& clipToBox(const std::array<Vec3, 3>& triangle, const Bounds3& box, Polygon (&buffers)[2]) {
  Polygon* polygon = &buffers[0];
  Polygon* spare = &buffers[1];
  polygon->size = 0;
  Bounds3 triangle_bounds;
  for (const Vec3& p : triangle) {
    polygon->corners[polygon->size++] = p;
    triangle_bounds.extend(p);
  }
  bool clipped = false;
  clipToSlab<0>(box, triangle_bounds, polygon, spare, clipped);
  clipToSlab<1>(box, triangle_bounds, polygon, spare, clipped);
  clipToSlab<2>(box, triangle_bounds, polygon, spare, clipped);
  return *polygon;
}

// The part of the polygon on one side of the plane: the polygon itself, or
// its clipped part in spare.
const Polygon& partOn(const Polygon& polygon, int axis, float position, float sign, Polygon& spare) {
  switch (axis) {
    case 0: return clip<0>(polygon, position, sign, spare) ? spare : polygon;
    case 1: return clip<1>(polygon, position, sign, spare) ? spare : polygon;
    default: return clip<2>(polygon, position, sign, spare) ? spare : polygon;
  }
}

// Rounding moves a crossing by a few units in the last place of the
// coordinates it is interpolated from: the triangle's, which may be far
// larger than the box's (a large triangle through a small cell). A margin
// of many such units on each axis, by which the clipping planes move
// outwards and the bounds grow, keeps every point of the triangle in its
// part, even a sliver thinner than the rounding.
Vec3 roundingMargins(const std::array<Vec3, 3>& triangle, const Bounds3& box) {
  Vec3 margin;
  for (int axis = 0; axis < 3; ++axis) {
    const float magnitude = std::max({std::abs(triangle[0][axis]), std::abs(triangle[1][axis]),
                                      std::abs(triangle[2][axis]), std::abs(box.lo[axis]), std::abs(box.hi[axis])});
    margin[axis] = 16 * std::numeric_limits<float>::epsilon() * magnitude;
  }
  return margin;
}

// The polygon's bounds grown by the margins, within the box.
Bounds3 boundsWithin(const Polygon& polygon, const Bounds3& box, const Vec3& margin) {
  if (polygon.size == 0) return Bounds3();
  Bounds3 bounds;
  for (int i = 0; i < polygon.size; ++i) bounds.extend(polygon.corners[i]);
  return Bounds3::intersection(Bounds3(bounds.lo - margin, bounds.hi + margin), box);
}

}  // namespace

PartBounds clippedPartBounds(const std::array<Vec3, 3>& triangle, const Bounds3& box, int axis, float position) {
  const Vec3 margin = roundingMargins(triangle, box);
  Polygon buffers[2];
  const Polygon& inside = clipToBox(triangle, Bounds3(box.lo - margin, box.hi + margin), buffers);
  const auto [below_box, above_box] = box.halves(axis, position);
  Polygon part;
  PartBounds parts;
  parts.below = boundsWithin(partOn(inside, axis, position + margin[axis], -1, part), below_box, margin);
  parts.above = boundsWithin(partOn(inside, axis, position - margin[axis], 1, part), above_box, margin);
  return parts;
}

}  // namespace kdtrace
