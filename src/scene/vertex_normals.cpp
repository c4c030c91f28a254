#include "scene/vertex_normals.h"

namespace kdtrace {

void computeVertexNormals(Mesh& mesh) {
  mesh.normals.assign(mesh.positions.size(), Vec3());
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    Vec3 n = cross(mesh.vertex(i, 1) - mesh.vertex(i, 0), mesh.vertex(i, 2) - mesh.vertex(i, 0));
    for (std::uint32_t corner : mesh.triangles[i]) mesh.normals[corner] += n;
  }
  for (Vec3& n : mesh.normals) n = dot(n, n) > 0 ? normalize(n) : Vec3(0, 1, 0);
}

}  // namespace kdtrace
