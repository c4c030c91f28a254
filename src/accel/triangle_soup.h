#pragma once
// The triangles an accelerator traces: three corners each, stored together
// so that a test reads one contiguous record.

#include "geometry/bounds3.h"
#include "scene/mesh.h"

#include <array>
#include <cmath>
#include <vector>

namespace kdtrace {

struct TriangleSoup {
  std::vector<std::array<Vec3, 3>> corners;

  TriangleSoup() = default;
  explicit TriangleSoup(const Mesh& mesh) {
    corners.reserve(mesh.triangles.size());
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
      corners.push_back({mesh.vertex(i, 0), mesh.vertex(i, 1), mesh.vertex(i, 2)});
  }

  std::size_t size() const { return corners.size(); }

  Bounds3 bounds(std::size_t i) const {
    Bounds3 b;
    for (const Vec3& p : corners[i]) b.extend(p);
    return b;
  }

  // A triangle with a NaN or infinite coordinate, which no test can hit.
  bool isNonFinite(std::size_t i) const {
    for (const Vec3& p : corners[i])
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return true;
    return false;
  }
};

}  // namespace kdtrace
