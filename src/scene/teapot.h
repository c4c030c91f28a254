#pragma once
// The Utah teapot, tessellated by the project from Newell's 32 Bézier
// patches (data/newell-teapot.bpt, embedded at build time).

#include "scene/bezier_patch.h"
#include "scene/mesh.h"

#include <vector>

namespace kdtrace {

// The tessellation of the course's teapot.obj: 10 x 10 quads per patch.
constexpr int kCourseTessellation = 10;

// Newell's patches, z up.
const std::vector<BezierPatch>& newellTeapotPatches();

// N x N quads per patch, two triangles each; vertices welded, the
// zero-area triangles at the lid's and bottom's poles dropped, and the
// result turned y up: (x, y, z) -> (x, z, -y). N = 10 gives 6,320
// triangles.
Mesh makeTeapot(int quads_per_side = kCourseTessellation);

}  // namespace kdtrace
