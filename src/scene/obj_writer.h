#pragma once
// Writes a mesh as Wavefront OBJ: v, vn and f a//a b//b c//c lines.

#include "scene/mesh.h"

#include <ostream>

namespace kdtrace {

void writeObj(const Mesh& mesh, std::ostream& out);

}  // namespace kdtrace
