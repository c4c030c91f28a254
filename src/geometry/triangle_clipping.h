#pragma once
// The box of the part of a triangle inside an axis-aligned box, for
// "perfect splits": a straddling triangle's events in each child come from
// its clipped part, not from its whole box.

#include "geometry/bounds3.h"

#include <array>

namespace kdtrace {

// Clips the triangle against the six planes of the box (Sutherland and
// Hodgman) and returns the bounds of what is left, within the box; an empty
// box when the triangle misses it.
Bounds3 clippedBounds(const std::array<Vec3, 3>& triangle, const Bounds3& box);

}  // namespace kdtrace
