#pragma once
// The box of the part of a triangle inside an axis-aligned box, for
// "perfect splits": a straddling triangle's events in each child come from
// its clipped part, not from its whole box.

#include "geometry/bounds3.h"

#include <array>

namespace kdtrace {

// The bounds of a triangle's parts on the two sides of a plane.
struct PartBounds {
  Bounds3 below, above;
};

// Clips the triangle against the six planes of the box (Sutherland and
// Hodgman), parts what is left at the plane x[axis] = position, and
// returns the bounds of the two parts, each within its half of the box;
// an empty box for a half the triangle misses. Clipping once for both
// halves, not once for each, takes the box's planes once.
PartBounds clippedPartBounds(const std::array<Vec3, 3>& triangle, const Bounds3& box, int axis, float position);

}  // namespace kdtrace
