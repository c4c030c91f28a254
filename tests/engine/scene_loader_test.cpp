// Scene files: OBJ through tinyobjloader, PLY (plain or gzip) through
// Assimp; bad files fail with the file and, for OBJ and ASCII PLY, the line.

#include "scene/scene_loader.h"
#include "support/run_command.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace kdtrace {
namespace {

class SceneFiles : public ::testing::Test {
protected:
  std::string directory = test_support::makeTemporaryDirectory();

  std::string write(const std::string& name, const std::string& content) {
    std::string path = directory + "/" + name;
    std::ofstream(path, std::ios::binary) << content;
    return path;
  }

  std::string errorOf(const std::string& path) {
    try {
      loadMesh(path);
    } catch (const std::runtime_error& error) {
      return error.what();
    }
    return "no error";
  }
};

const char* kSquareVertices = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 1.5 0\n";

TEST_F(SceneFiles, TriangulatesPolygons) {
  Mesh mesh = loadMesh(write("poly.obj", std::string(kSquareVertices) + "f 1 2 3 4\nf 1 2 3 5 4\n"));
  EXPECT_EQ(mesh.triangles.size(), 2u + 3u);
}

TEST_F(SceneFiles, ReadsNegativeIndicesAndAllCornerForms) {
  std::string obj = std::string(kSquareVertices) +
                    "vt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\n"
                    "f -5 -4 -3\nf 1/1 2/2 3/3\nf 1//1 3//1 4//1\nf 1/1/1 2/2/1 3/3/1\n";
  Mesh mesh = loadMesh(write("forms.obj", obj));
  ASSERT_EQ(mesh.triangles.size(), 4u);
  EXPECT_EQ(mesh.positions[mesh.triangles[0][2]].x, 1.0f);
  EXPECT_EQ(mesh.positions[mesh.triangles[0][2]].y, 1.0f);
}

TEST_F(SceneFiles, ComputesMissingNormals) {
  Mesh mesh = loadMesh(write("flat.obj", std::string(kSquareVertices) + "f 1 2 3\nf 1 3 4\n"));
  ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
  for (const Vec3& n : mesh.normals) {
    EXPECT_NEAR(n.z, 1.0f, 1e-6f);
    EXPECT_NEAR(length(n), 1.0f, 1e-6f);
  }
}

TEST_F(SceneFiles, KeepsGivenNormals) {
  Mesh mesh = loadMesh(write("n.obj", std::string(kSquareVertices) + "vn 0 0 -2\nf 1//1 2//1 3//1\n"));
  for (const Vec3& n : mesh.normals) EXPECT_FLOAT_EQ(n.z, -1.0f);
}

TEST_F(SceneFiles, ObjErrorsNameFileAndLine) {
  std::string v = kSquareVertices;
  EXPECT_EQ(errorOf(write("a.obj", v + "v 1 x2 3\n")), directory + "/a.obj:6: malformed number 'x2'");
  EXPECT_EQ(errorOf(write("b.obj", v + "f 1 2 9\n")), directory + "/b.obj:6: vertex index 9 is out of range (1..5)");
  EXPECT_EQ(errorOf(write("c.obj", v + "f 0 1 2\n")), directory + "/c.obj:6: vertex index 0 is out of range (1..5)");
  EXPECT_EQ(errorOf(write("d.obj", v + "f 1//3 2//1 3//1\n")),
            directory + "/d.obj:6: normal index 3 is out of range (none defined so far)");
  EXPECT_EQ(errorOf(write("e.obj", v + "f 1 2\n")), directory + "/e.obj:6: a face needs at least 3 vertices, not 2");
  EXPECT_EQ(errorOf(write("f.obj", v + "f 1 2a 3\n")), directory + "/f.obj:6: malformed vertex index '2a'");
  EXPECT_EQ(errorOf(write("g.obj", "v 1 2\n")), directory + "/g.obj:1: expected 3 numbers");
  EXPECT_EQ(errorOf(write("h.obj", v)), directory + "/h.obj: no triangles");
  EXPECT_EQ(errorOf(directory + "/missing.obj"), directory + "/missing.obj: cannot open the file");
  EXPECT_EQ(errorOf(write("scene.stl", "")), directory + "/scene.stl: unknown scene format (expected .obj, .ply or .ply.gz)");
}

const char* kPly =
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 2\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n";

TEST_F(SceneFiles, ReadsPly) {
  Mesh mesh = loadMesh(write("square.ply", kPly));
  ASSERT_EQ(mesh.triangles.size(), 2u);
  EXPECT_EQ(mesh.positions.size(), 4u);
  EXPECT_NEAR(std::abs(mesh.normals[0].z), 1.0f, 1e-6f);
}

TEST_F(SceneFiles, ReadsGzipCompressedPly) {
  std::string path = directory + "/square.ply.gz";
  gzFile file = gzopen(path.c_str(), "wb");
  ASSERT_NE(file, nullptr);
  gzputs(file, kPly);
  gzclose(file);
  EXPECT_EQ(loadMesh(path).triangles.size(), 2u);
}

TEST_F(SceneFiles, BadPlyNamesTheFile) {
  std::string path = write("bad.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nend_header\n1\n");
  std::string error = errorOf(path);
  EXPECT_EQ(error.rfind(path + ": ", 0), 0u) << error;
  EXPECT_EQ(errorOf(directory + "/missing.ply"), directory + "/missing.ply: cannot open the file");
}

const char* kPlyHeader =
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 2\nproperty list uchar int vertex_indices\nend_header\n";  // 9 lines
const char* kPlyVertices = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n";                  // lines 10 to 13

// Assimp alone reads a file that ends early as if whole and passes on
// indices out of range (a negative one crashed the build that read it).
TEST_F(SceneFiles, PlyErrorsNameFileLineAndProblem) {
  const std::string head = std::string(kPlyHeader) + kPlyVertices;
  const auto error = [&](const std::string& name, const std::string& content) {
    return errorOf(write(name, content)).substr(directory.size() + 1);
  };
  EXPECT_EQ(error("a.ply", head + "3 0 1 99\n3 0 2 3\n"), "a.ply:14: face 1: vertex index 99 is out of range (0..3)");
  EXPECT_EQ(error("b.ply", head + "3 0 1 2\n3 0 -1 3\n"), "b.ply:15: face 2: vertex index -1 is out of range (0..3)");
  EXPECT_EQ(error("c.ply", head + "3 0 1 2\n"), "c.ply: the file ends at face 2 of 2");
  EXPECT_EQ(error("d.ply", std::string(kPlyHeader) + "0 0 0\n1 0 0\n"), "d.ply: the file ends at vertex 3 of 4");
  EXPECT_EQ(error("e.ply", head + "3 0 1 2\n3 0 2\n"), "e.ply:15: too few values for face 2");
  EXPECT_EQ(error("f.ply", head + "3 0 1 2 3\n3 0 2 3\n"), "f.ply:14: too many values for face 1");
  EXPECT_EQ(error("g.ply", std::string(kPlyHeader) + "0 0 0\n1 x 0\n"), "g.ply:11: malformed number 'x'");
  EXPECT_EQ(error("h.ply", head + "3 0 1 2.5\n3 0 2 3\n"), "h.ply:14: malformed number '2.5'");
  EXPECT_EQ(error("i.ply", "ply\nformat ascii 1.0\nelement vertex 4\n"), "i.ply: the header has no end_header");
  EXPECT_EQ(error("j.ply", "solid cube\n"), "j.ply:1: not a PLY file ('ply' is not its first line)");
  EXPECT_EQ(error("k.ply", "ply\nformat ascii 1.0\nelement vertex 4\nproperty float128 x\nend_header\n"),
            "k.ply:4: unknown property type 'float128'");
}

// A binary PLY square (two triangles), its header's format given; its
// values in that byte order.
std::string binaryPly(const std::string& format, const std::vector<int>& corners, std::size_t cut = 0) {
  std::string header = "ply\nformat " + format +
                       " 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                       "element face 2\nproperty list uchar int vertex_indices\nend_header\n";
  const bool big = format == "binary_big_endian";
  std::string data;
  const auto put = [&](const void* value, std::size_t size) {
    std::string bytes(static_cast<const char*>(value), size);
    if (big) std::reverse(bytes.begin(), bytes.end());
    data += bytes;
  };
  for (float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 1.f, 1.f, 0.f, 0.f, 1.f, 0.f}) put(&v, sizeof v);
  for (std::size_t f = 0; f < 2; ++f) {
    const unsigned char three = 3;
    put(&three, 1);
    for (std::size_t k = 0; k < 3; ++k) put(&corners[3 * f + k], sizeof(int));
  }
  return header + data.substr(0, data.size() - cut);
}

TEST_F(SceneFiles, ReadsAndChecksBinaryPly) {
  const std::vector<int> square = {0, 1, 2, 0, 2, 3};
  for (const char* format : {"binary_little_endian", "binary_big_endian"}) {
    SCOPED_TRACE(format);
    Mesh mesh = loadMesh(write("square.ply", binaryPly(format, square)));
    ASSERT_EQ(mesh.triangles.size(), 2u);
    EXPECT_EQ(mesh.positions[mesh.triangles[1][1]].y, 1.0f);
    EXPECT_EQ(errorOf(write("short.ply", binaryPly(format, square, 1))),
              directory + "/short.ply: the file ends at face 2 of 2");
    EXPECT_EQ(errorOf(write("far.ply", binaryPly(format, {0, 1, 2, 0, 7, 3}))),
              directory + "/far.ply: face 2: vertex index 7 is out of range (0..3)");
  }
}

}  // namespace
}  // namespace kdtrace
