#pragma once
// A bicubic Bézier patch: 4 x 4 control points, evaluated with its partial
// derivatives so that tessellations get exact surface normals.

#include "geometry/vec3.h"

#include <array>

namespace kdtrace {

struct BezierPatch {
  // control[row][column]; u runs along the rows, v along the columns.
  std::array<std::array<Vec3, 4>, 4> control;

  Vec3 position(float u, float v) const;

  // The surface normal, unit length. Where the patch degenerates to a point
  // (the teapot's lid and bottom poles) the derivatives vanish; the normal
  // is then the limit taken from just inside the patch.
  Vec3 normal(float u, float v) const;

private:
  Vec3 derivativeU(float u, float v) const;
  Vec3 derivativeV(float u, float v) const;
};

}  // namespace kdtrace
