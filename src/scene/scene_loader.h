#pragma once
// Loads a triangle mesh from a file, chosen by its extension: Wavefront OBJ
// (.obj) through tinyobjloader, Stanford PLY (.ply, or gzip-compressed
// .ply.gz) through Assimp. Polygons are triangulated; missing normals are
// computed. Bad files throw std::runtime_error "FILE[:LINE]: problem".

#include "scene/mesh.h"

#include <string>

namespace kdtrace {

Mesh loadMesh(const std::string& path);

Mesh loadObj(const std::string& path);
Mesh loadPly(const std::string& path);

}  // namespace kdtrace
