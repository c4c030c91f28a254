#pragma once
// An indexed triangle mesh with one normal per vertex.

#include "geometry/vec3.h"

#include <array>
#include <cstdint>
#include <vector>

namespace kdtrace {

struct Mesh {
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;  // one per position, unit length
  std::vector<std::array<std::uint32_t, 3>> triangles;

  Vec3 vertex(std::size_t triangle, int corner) const {
    return positions[triangles[triangle][corner]];
  }
};

}  // namespace kdtrace
