// PLY files through Assimp, read into memory by zlib, which inflates the
// gzip-compressed ones (the Stanford scans come as .ply.gz) on the way.

#include "scene/scene_loader.h"
#include "scene/vertex_normals.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <zlib.h>

#include <stdexcept>
#include <vector>

namespace kdtrace {
namespace {

std::vector<char> inflateFile(const std::string& path) {
  gzFile file = gzopen(path.c_str(), "rb");
  if (file == nullptr) throw std::runtime_error(path + ": cannot open the file");
  std::vector<char> data;
  char buffer[1 << 16];
  int read;
  while ((read = gzread(file, buffer, sizeof buffer)) > 0) data.insert(data.end(), buffer, buffer + read);
  int error_code = Z_OK;
  std::string error = read < 0 ? gzerror(file, &error_code) : "";
  gzclose(file);
  if (read < 0) throw std::runtime_error(path + ": " + error);
  return data;
}

void appendMesh(const aiMesh& source, Mesh& mesh, bool& all_normals) {
  const auto first = static_cast<std::uint32_t>(mesh.positions.size());
  all_normals = all_normals && source.HasNormals();
  for (unsigned i = 0; i < source.mNumVertices; ++i) {
    const aiVector3D& p = source.mVertices[i];
    mesh.positions.emplace_back(p.x, p.y, p.z);
    mesh.normals.push_back(source.HasNormals()
                               ? normalize(Vec3(source.mNormals[i].x, source.mNormals[i].y, source.mNormals[i].z))
                               : Vec3());
  }
  for (unsigned f = 0; f < source.mNumFaces; ++f) {
    const aiFace& face = source.mFaces[f];
    if (face.mNumIndices != 3) continue;  // points and lines left by triangulation
    mesh.triangles.push_back({first + face.mIndices[0], first + face.mIndices[1], first + face.mIndices[2]});
  }
}

}  // namespace

Mesh loadPly(const std::string& path) {
  Assimp::Importer importer;
  const unsigned flags = aiProcess_Triangulate | aiProcess_SortByPType;
  // zlib reads uncompressed files unchanged, so one path serves both.
  std::vector<char> data = inflateFile(path);
  const aiScene* scene = importer.ReadFileFromMemory(data.data(), data.size(), flags, "ply");
  if (scene == nullptr) throw std::runtime_error(path + ": " + importer.GetErrorString());
  Mesh mesh;
  bool all_normals = true;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) appendMesh(*scene->mMeshes[m], mesh, all_normals);
  if (mesh.triangles.empty()) throw std::runtime_error(path + ": no triangles");
  if (!all_normals) computeVertexNormals(mesh);
  return mesh;
}

}  // namespace kdtrace
