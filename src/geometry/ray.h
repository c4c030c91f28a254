#pragma once
// A ray origin + t * direction; the direction need not be unit length.

#include "geometry/vec3.h"

#include <cstdint>

namespace kdtrace {

struct Ray {
  Vec3 origin;
  Vec3 direction;

  Vec3 at(float t) const { return origin + direction * t; }
};

// Where a ray meets a triangle: the ray parameter and the barycentric
// weights u, v of the triangle's first and second corner.
struct Hit {
  float t = 0;
  float u = 0;
  float v = 0;
  std::uint32_t triangle = 0;
};

// Whether a hit of triangle at t replaces the nearest hit so far (at
// best_t, of best_triangle): at equal t the higher index wins, as brute
// force's loop over the triangles in order ends with.
inline bool replacesNearest(bool found, float t, float best_t, std::uint32_t triangle,
                            std::uint32_t best_triangle) {
  return !found || t != best_t || triangle > best_triangle;
}

}  // namespace kdtrace
