// PLY files through Assimp, read into memory by zlib, which inflates the
// gzip-compressed ones (the Stanford scans come as .ply.gz) on the way.
// Assimp reads a file that ends early as if whole (repeating its last face
// for the missing ones) and passes on vertex indices out of range, which
// crash whatever reads the mesh; a first pass over the data the header
// declares catches those, so that a bad file fails with its problem (and,
// for ASCII files, its line) instead of giving a wrong mesh.

#include "scene/scene_loader.h"
#include "scene/text_words.h"
#include "scene/vertex_normals.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string_view>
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

// A PLY scalar type: its size in bytes and what its bytes hold.
struct PlyType {
  enum Kind { signed_integer, unsigned_integer, real };
  int size = 0;
  Kind kind = real;
};

// The type a header names (each has an old name and a sized one).
bool plyType(const std::string& name, PlyType& type) {
  static const struct {
    const char* names[2];
    PlyType type;
  } types[] = {
      {{"char", "int8"}, {1, PlyType::signed_integer}},   {{"uchar", "uint8"}, {1, PlyType::unsigned_integer}},
      {{"short", "int16"}, {2, PlyType::signed_integer}}, {{"ushort", "uint16"}, {2, PlyType::unsigned_integer}},
      {{"int", "int32"}, {4, PlyType::signed_integer}},   {{"uint", "uint32"}, {4, PlyType::unsigned_integer}},
      {{"float", "float32"}, {4, PlyType::real}},         {{"double", "float64"}, {8, PlyType::real}}};
  for (const auto& t : types) {
    if (name == t.names[0] || name == t.names[1]) {
      type = t.type;
      return true;
    }
  }
  return false;
}

// A property of an element: a scalar, or a list (its count, then its items).
struct PlyProperty {
  bool list = false;
  PlyType count, item;  // count: lists only
  bool vertex_indices = false;  // a face's corners, checked against the vertices
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

// Walks every element the header declares, every value of ASCII data
// parsed as a number, and every face's vertex indices checked to lie
// among the vertices.
class PlyChecker {
public:
  PlyChecker(const std::string& path, const std::vector<char>& data) : path_(path), data_(data.data(), data.size()) {}

  void check() {
    readHeader();
    if (format_.empty()) failAtEnd("the header names no format");
    for (const PlyElement& element : elements_)
      if (element.name == "vertex") vertices_ = element.count;
    if (format_ == "ascii")
      checkAscii();
    else
      checkBinary(format_ == "binary_big_endian");
  }

private:
  [[noreturn]] void fail(const std::string& problem) const {
    throw std::runtime_error(path_ + (line_number_ > 0 ? ":" + std::to_string(line_number_) : "") + ": " + problem);
  }
  // A problem of the file's end, named without a line.
  [[noreturn]] void failAtEnd(const std::string& problem) {
    line_number_ = 0;
    fail(problem);
  }
  [[noreturn]] void failEnded(const PlyElement& element, std::uint64_t i) {
    failAtEnd("the file ends at " + element.name + " " + std::to_string(i + 1) + " of " +
              std::to_string(element.count));
  }

  // The next line of the data (without its end), false at the end.
  bool nextLine(std::string_view& line) {
    if (position_ >= data_.size()) return false;
    std::size_t end = data_.find('\n', position_);
    if (end == std::string_view::npos) end = data_.size();
    line = data_.substr(position_, end - position_);
    position_ = end + 1;
    ++line_number_;
    return true;
  }

  static std::vector<std::string> words(std::string_view line) {
    std::vector<std::string_view> views;
    splitWords(line, views);
    return {views.begin(), views.end()};
  }

  void readHeader() {
    std::string_view line;
    if (!nextLine(line) || words(line) != std::vector<std::string>{"ply"})
      fail("not a PLY file ('ply' is not its first line)");
    while (true) {
      if (!nextLine(line)) failAtEnd("the header has no end_header");
      const std::vector<std::string> w = words(line);
      if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
      if (w[0] == "end_header") return;
      if (w[0] == "format" && w.size() >= 2) {
        format_ = w[1];
        if (format_ != "ascii" && format_ != "binary_little_endian" && format_ != "binary_big_endian")
          fail("unknown format '" + format_ + "'");
      } else if (w[0] == "element" && w.size() == 3) {
        PlyElement element;
        element.name = w[1];
        if (!parseNumber(std::string_view(w[2]), element.count)) fail("malformed element count '" + w[2] + "'");
        elements_.push_back(element);
      } else if (w[0] == "property") {
        addProperty(w);
      } else {
        fail("malformed header line '" + std::string(line) + "'");
      }
    }
  }

  void addProperty(const std::vector<std::string>& w) {
    if (elements_.empty()) fail("a property before any element");
    PlyProperty property;
    property.list = w.size() == 5 && w[1] == "list";
    if (!property.list && w.size() != 3) fail("malformed property");
    const std::string& item_type = property.list ? w[3] : w[1];
    if (property.list && !plyType(w[2], property.count)) fail("unknown property type '" + w[2] + "'");
    if (!plyType(item_type, property.item)) fail("unknown property type '" + item_type + "'");
    if (property.list && property.count.kind == PlyType::real) fail("a list's count must be an integer type");
    const std::string& name = w.back();
    property.vertex_indices =
        property.list && elements_.back().name == "face" && (name == "vertex_indices" || name == "vertex_index");
    if (property.vertex_indices && property.item.kind == PlyType::real)
      fail("a face's vertex indices must be integers");
    elements_.back().properties.push_back(property);
  }

  void checkIndex(const PlyElement& element, std::uint64_t i, long long index) const {
    if (index >= 0 && static_cast<std::uint64_t>(index) < vertices_) return;
    fail(element.name + " " + std::to_string(i + 1) + ": vertex index " + std::to_string(index) + " is out of range " +
         (vertices_ > 0 ? "(0.." + std::to_string(vertices_ - 1) + ")" : "(no vertices)"));
  }

  // One element per line, its values separated by spaces.
  void checkAscii() {
    for (const PlyElement& element : elements_) {
      for (std::uint64_t i = 0; i < element.count; ++i) {
        std::string_view line;
        do {
          if (!nextLine(line)) failEnded(element, i);
          splitWords(line, values_);
        } while (values_.empty());
        std::size_t next = 0;
        const auto take = [&](const PlyType& type) {
          if (next == values_.size()) fail("too few values for " + element.name + " " + std::to_string(i + 1));
          return number(values_[next++], type);
        };
        for (const PlyProperty& property : element.properties) {
          if (!property.list) {
            take(property.item);
            continue;
          }
          const long long count = take(property.count);
          if (count < 0) fail("negative list count in " + element.name + " " + std::to_string(i + 1));
          for (long long k = 0; k < count; ++k) {
            const long long value = take(property.item);
            if (property.vertex_indices) checkIndex(element, i, value);
          }
        }
        if (next != values_.size()) fail("too many values for " + element.name + " " + std::to_string(i + 1));
      }
    }
  }

  // The word read as a value of the type, whole words only: an integer
  // type's value, or for a real type (whose values the check only reads) 0.
  long long number(std::string_view word, const PlyType& type) const {
    long long integer = 0;
    double real = 0;
    const bool read = type.kind == PlyType::real ? parseNumber(word, real) : parseNumber(word, integer);
    if (!read) fail("malformed number '" + std::string(word) + "'");
    return integer;
  }

  // Values in the file's byte order, one element after another.
  void checkBinary(bool big_endian) {
    line_number_ = 0;
    for (const PlyElement& element : elements_) {
      // (An element of no properties takes no bytes, however many.)
      for (std::uint64_t i = 0; i < element.count && !element.properties.empty(); ++i) {
        for (const PlyProperty& property : element.properties) {
          if (!property.list) {
            skip(element, i, property.item.size);
            continue;
          }
          const long long count = integer(element, i, property.count, big_endian);
          if (count < 0) fail("negative list count in " + element.name + " " + std::to_string(i + 1));
          if (!property.vertex_indices) {
            skip(element, i, static_cast<std::uint64_t>(count) * property.item.size);
            continue;
          }
          for (long long k = 0; k < count; ++k) checkIndex(element, i, integer(element, i, property.item, big_endian));
        }
      }
    }
  }

  void skip(const PlyElement& element, std::uint64_t i, std::uint64_t bytes) {
    if (bytes > data_.size() - position_) failEnded(element, i);
    position_ += bytes;
  }

  long long integer(const PlyElement& element, std::uint64_t i, const PlyType& type, bool big_endian) {
    const std::size_t at = position_;
    skip(element, i, static_cast<std::uint64_t>(type.size));
    unsigned char bytes[8] = {};
    std::memcpy(bytes, data_.data() + at, static_cast<std::size_t>(type.size));
    std::uint64_t bits = 0;
    for (int b = 0; b < type.size; ++b) bits |= std::uint64_t(bytes[big_endian ? type.size - 1 - b : b]) << (8 * b);
    const bool negative = type.kind == PlyType::signed_integer && (bits >> (8 * type.size - 1)) != 0;
    return negative ? static_cast<long long>(bits) - (1ll << (8 * type.size - 1)) * 2 : static_cast<long long>(bits);
  }

  const std::string& path_;
  std::string_view data_;
  std::size_t position_ = 0;
  long line_number_ = 0;
  std::string format_;
  std::vector<PlyElement> elements_;
  std::uint64_t vertices_ = 0;
  std::vector<std::string_view> values_;  // an ASCII line's, kept from line to line
};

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
  PlyChecker(path, data).check();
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
