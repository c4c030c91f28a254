#include "geometry/triangle_clipping.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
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
  const auto outside = [&](const Vec3& p) { return sign * (p[Axis] - position) < 0; };
  if (std::none_of(polygon.corners.begin(), polygon.corners.begin() + polygon.size, outside)) return false;
  out.size = 0;
  for (int i = 0; i < polygon.size; ++i) {
    const Vec3& p = polygon.corners[i];
    const Vec3& q = polygon.corners[(i + 1) % polygon.size];
    float dp = sign * (p[Axis] - position), dq = sign * (q[Axis] - position);
    if (dp >= 0) out.corners[out.size++] = p;
    if ((dp < 0 && dq > 0) || (dp > 0 && dq < 0)) {
      Vec3 crossing = p + (q - p) * (dp / (dp - dq));
      crossing[Axis] = position;  // exactly on the plane, whatever the rounding
      out.corners[out.size++] = crossing;
    }
  }
  return true;
}

}  // namespace

Bounds3 clippedBounds(const std::array<Vec3, 3>& triangle, const Bounds3& box) {
  // Clipped from one buffer into the other, and back.
  Polygon buffers[2];
  Polygon* polygon = &buffers[0];
  Polygon* spare = &buffers[1];
  for (const Vec3& p : triangle) polygon->corners[polygon->size++] = p;
  const auto clipToSlab = [&](auto axis) {
    if (clip<axis()>(*polygon, box.lo[axis()], 1, *spare)) std::swap(polygon, spare);
    if (clip<axis()>(*polygon, box.hi[axis()], -1, *spare)) std::swap(polygon, spare);
  };
  clipToSlab(std::integral_constant<int, 0>());
  clipToSlab(std::integral_constant<int, 1>());
  clipToSlab(std::integral_constant<int, 2>());
  if (polygon->size == 0) return Bounds3();
  Bounds3 bounds;
  for (int i = 0; i < polygon->size; ++i) bounds.extend(polygon->corners[i]);
  // The crossings are rounded, possibly to just inside the true triangle: a
  // few units in the last place outwards keep the bounds conservative, and
  // the box keeps them inside.
  for (int axis = 0; axis < 3; ++axis) {
    float margin = 16 * std::numeric_limits<float>::epsilon() *
                   std::max(std::abs(bounds.lo[axis]), std::abs(bounds.hi[axis]));
    bounds.lo[axis] -= margin;
    bounds.hi[axis] += margin;
  }
  return Bounds3::intersection(bounds, box);
}

}  // namespace kdtrace
