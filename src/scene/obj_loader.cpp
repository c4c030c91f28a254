// OBJ files through tinyobjloader. tinyobjloader reads what is well formed
// and triangulates polygons, but reads a malformed number as 0 and keeps
// face indices out of range; a first pass over the lines catches those, so
// that a bad file fails with its line instead of giving a wrong mesh.

#include "scene/scene_loader.h"
#include "scene/text_words.h"
#include "scene/vertex_normals.h"

#include <tiny_obj_loader.h>

#include <fstream>
#include <stdexcept>
#include <unordered_map>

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
      splitWords(line, words_);
      if (words_.empty()) continue;
      const std::string_view keyword = words_[0];
      if (keyword == "v") checkNumbers(3, vertices_);
      else if (keyword == "vn") checkNumbers(3, normals_);
      else if (keyword == "vt") checkNumbers(1, texcoords_);
      else if (keyword == "f") checkFace();
    }
  }

private:
  [[noreturn]] void fail(const std::string& problem) const {
    throw std::runtime_error(path_ + ":" + std::to_string(line_number_) + ": " + problem);
  }

  void checkNumbers(std::size_t at_least, long& count) {
    for (std::size_t i = 1; i < words_.size(); ++i) {
      double number;
      if (!parseNumber(words_[i], number)) fail("malformed number '" + std::string(words_[i]) + "'");
    }
    if (words_.size() - 1 < at_least) fail("expected " + std::to_string(at_least) + " numbers");
    ++count;
  }

  void checkIndex(std::string_view text, long count, const char* what) const {
    long index = 0;
    if (!parseNumber(text, index)) fail(std::string("malformed ") + what + " index '" + std::string(text) + "'");
    long resolved = index < 0 ? count + index : index - 1;
    if (index == 0 || resolved < 0 || resolved >= count)
      fail(std::string(what) + " index " + std::to_string(index) + " is out of range " +
           (count > 0 ? "(1.." + std::to_string(count) + ")" : "(none defined so far)"));
  }

  void checkFace() {
    for (std::size_t i = 1; i < words_.size(); ++i) {
      const std::string_view corner = words_[i];
      const std::size_t first = corner.find('/');
      checkIndex(corner.substr(0, first), vertices_, "vertex");
      if (first == std::string_view::npos) continue;
      const std::size_t second = corner.find('/', first + 1);
      const std::string_view texcoord =
          corner.substr(first + 1, second == std::string_view::npos ? std::string_view::npos : second - first - 1);
      if (!texcoord.empty()) checkIndex(texcoord, texcoords_, "texture coordinate");
      if (second != std::string_view::npos) checkIndex(corner.substr(second + 1), normals_, "normal");
    }
    const std::size_t corners = words_.size() - 1;
    if (corners < 3) fail("a face needs at least 3 vertices, not " + std::to_string(corners));
  }

  const std::string& path_;
  long line_number_ = 0, vertices_ = 0, normals_ = 0, texcoords_ = 0;
  std::vector<std::string_view> words_;  // the line's, kept from line to line
};

Vec3 vec3At(const std::vector<tinyobj::real_t>& values, int index) {
  std::size_t i = static_cast<std::size_t>(index) * 3;
  return {values[i], values[i + 1], values[i + 2]};
}

// OBJ indexes positions and normals separately; the mesh wants one normal
// per vertex, so each distinct (position, normal) pair becomes a vertex.
Mesh toMesh(const tinyobj::attrib_t& attrib, const std::vector<tinyobj::shape_t>& shapes) {
  Mesh mesh;
  // Keyed by the pair's two indices in one number (normal -1: none).
  std::unordered_map<std::uint64_t, std::uint32_t> vertex_of;
  vertex_of.reserve(attrib.vertices.size() / 3);
  bool all_normals = true;
  for (const tinyobj::shape_t& shape : shapes) {
    const auto& indices = shape.mesh.indices;
    for (std::size_t i = 0; i + 2 < indices.size(); i += 3) {
      std::array<std::uint32_t, 3> triangle;
      for (int k = 0; k < 3; ++k) {
        const tinyobj::index_t& index = indices[i + k];
        all_normals = all_normals && index.normal_index >= 0;
        const std::uint64_t key =
            std::uint64_t(std::uint32_t(index.vertex_index)) << 32 | std::uint32_t(index.normal_index);
        auto [entry, added] = vertex_of.try_emplace(key, static_cast<std::uint32_t>(mesh.positions.size()));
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
