#pragma once
// A packet of rays, structure of arrays: one lane per ray.

#include "geometry/simd_lanes.h"

namespace kdtrace {

template <typename Lanes>
struct RayPacket {
  Lanes ox, oy, oz, dx, dy, dz;
};

}  // namespace kdtrace
