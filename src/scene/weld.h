#pragma once
// Welds a triangle soup into an indexed mesh.

#include "scene/mesh.h"

namespace kdtrace {

// Merges vertices closer than tolerance into one, whose normal is the
// normalised sum of the merged normals (so seams and poles, where several
// patches meet, get one shared normal), and drops the triangles that
// welding leaves with two equal corners (zero area).
Mesh weldVertices(const Mesh& soup, float tolerance);

}  // namespace kdtrace
