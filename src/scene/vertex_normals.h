#pragma once
// Smooth vertex normals for meshes that come without them.

#include "scene/mesh.h"

namespace kdtrace {

// Sets each vertex normal to the normalised sum of its triangles' normals,
// weighted by area (the unnormalised cross product). A vertex of only
// zero-area triangles gets (0, 1, 0).
void computeVertexNormals(Mesh& mesh);

}  // namespace kdtrace
