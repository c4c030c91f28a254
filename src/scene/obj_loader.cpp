// OBJ files through tinyobjloader. tinyobjloader reads what is well formed
// and triangulates polygons, but reads a malformed number as 0 and keeps
// face indices out of range; a first pass over the lines catches those, so
// that a bad file fails with its line instead of giving a wrong mesh.

#include "scene/scene_loader.h"
#include "scene/vertex_normals.h"

#include <tiny_obj_loader.h>

#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace kdtrace {
namespace {

class ObjChecker {
public:
  explicit ObjChecker(const std::string& path) : path_(path) {}

  void check() {
    std::ifstream in(path_);
    if (!in) throw std::runtime_error(path_ + ": cannot open the file");
    std::string line;
    while (std::getline(in, line)) {
      ++line_number_;
      std::istringstream fields(line);
      std::string keyword;
      if (!(fields >> keyword)) continue;
      if (keyword == "v") checkNumbers(fields, 3, vertices_);
      else if (keyword == "vn") checkNumbers(fields, 3, normals_);
      else if (keyword == "vt") checkNumbers(fields, 1, texcoords_);
      else if (keyword == "f") checkFace(fields);
    }
  }

private:
  [[noreturn]] void fail(const std::string& problem) const {
    throw std::runtime_error(path_ + ":" + std::to_string(line_number_) + ": " + problem);
  }

  void checkNumbers(std::istringstream& fields, int at_least, long& count) {
    int read = 0;
    std::string token;
    while (fields >> token) {
      char* end = nullptr;
      std::strtod(token.c_str(), &end);
      if (*end != '\0') fail("malformed number '" + token + "'");
      ++read;
    }
    if (read < at_least) fail("expected " + std::to_string(at_least) + " numbers");
    ++count;
  }

  void checkIndex(const std::string& text, long count, const char* what) const {
    errno = 0;
    char* end = nullptr;
    long index = std::strtol(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || errno != 0) fail(std::string("malformed ") + what + " index '" + text + "'");
    long resolved = index < 0 ? count + index : index - 1;
    if (index == 0 || resolved < 0 || resolved >= count)
      fail(std::string(what) + " index " + std::to_string(index) + " is out of range " +
           (count > 0 ? "(1.." + std::to_string(count) + ")" : "(none defined so far)"));
  }

  void checkFace(std::istringstream& fields) {
    int corners = 0;
    std::string token;
    while (fields >> token) {
      ++corners;
      std::size_t first = token.find('/');
      checkIndex(token.substr(0, first), vertices_, "vertex");
      if (first == std::string::npos) continue;
      std::size_t second = token.find('/', first + 1);
      std::string texcoord = token.substr(first + 1, second == std::string::npos ? std::string::npos : second - first - 1);
      if (!texcoord.empty()) checkIndex(texcoord, texcoords_, "texture coordinate");
      if (second != std::string::npos) checkIndex(token.substr(second + 1), normals_, "normal");
    }
    if (corners < 3) fail("a face needs at least 3 vertices, not " + std::to_string(corners));
  }

  const std::string& path_;
  long line_number_ = 0, vertices_ = 0, normals_ = 0, texcoords_ = 0;
};

Vec3 vec3At(const std::vector<tinyobj::real_t>& values, int index) {
  std::size_t i = static_cast<std::size_t>(index) * 3;
  return {values[i], values[i + 1], values[i + 2]};
}

// OBJ indexes positions and normals separately; the mesh wants one normal
// per vertex, so each distinct (position, normal) pair becomes a vertex.
Mesh toMesh(const tinyobj::attrib_t& attrib, const std::vector<tinyobj::shape_t>& shapes) {
  Mesh mesh;
  std::map<std::pair<int, int>, std::uint32_t> vertex_of;
  bool all_normals = true;
  for (const tinyobj::shape_t& shape : shapes) {
    const auto& indices = shape.mesh.indices;
    for (std::size_t i = 0; i + 2 < indices.size(); i += 3) {
      std::array<std::uint32_t, 3> triangle;
      for (int k = 0; k < 3; ++k) {
        const tinyobj::index_t& index = indices[i + k];
        all_normals = all_normals && index.normal_index >= 0;
        auto [entry, added] = vertex_of.try_emplace({index.vertex_index, index.normal_index},
                                                    static_cast<std::uint32_t>(mesh.positions.size()));
        if (added) {
          mesh.positions.push_back(vec3At(attrib.vertices, index.vertex_index));
          mesh.normals.push_back(index.normal_index >= 0 ? normalize(vec3At(attrib.normals, index.normal_index))
                                                         : Vec3());
        }
        triangle[k] = entry->second;
      }
      mesh.triangles.push_back(triangle);
    }
  }
  if (!all_normals) computeVertexNormals(mesh);
  return mesh;
}

}  // namespace

Mesh loadObj(const std::string& path) {
  ObjChecker(path).check();
  tinyobj::ObjReader reader;
  tinyobj::ObjReaderConfig config;
  config.triangulate = true;
  config.mtl_search_path = "";  // materials are not used
  if (!reader.ParseFromFile(path, config)) {
    std::string error = reader.Error();
    while (!error.empty() && error.back() == '\n') error.pop_back();
    throw std::runtime_error(path + ": " + error);
  }
  Mesh mesh = toMesh(reader.GetAttrib(), reader.GetShapes());
  if (mesh.triangles.empty()) throw std::runtime_error(path + ": no triangles");
  return mesh;
}

}  // namespace kdtrace
