#include "scene/obj_writer.h"

#include <cmath>
#include <cstdio>

namespace kdtrace {
namespace {

// Six decimals, as Blender writes, keep the course teapot's bounding box
// (-3..3.434, 0..3.15, -2..2) exact in the file.
void writeVector(std::ostream& out, const char* keyword, const Vec3& v) {
  // Values that print as zero are written as +0, never as "-0.000000".
  auto printable = [](float c) { return std::fabs(c) < 5e-7f ? 0.0 : static_cast<double>(c); };
  char line[128];
  std::snprintf(line, sizeof line, "%s %.6f %.6f %.6f\n", keyword, printable(v.x),
                printable(v.y), printable(v.z));
  out << line;
}

}  // namespace

void writeObj(const Mesh& mesh, std::ostream& out) {
  out << "# " << mesh.triangles.size() << " triangles, " << mesh.positions.size()
      << " vertices\n";
  for (const Vec3& p : mesh.positions) writeVector(out, "v", p);
  for (const Vec3& n : mesh.normals) writeVector(out, "vn", n);
  for (const auto& t : mesh.triangles) {
    out << "f " << t[0] + 1 << "//" << t[0] + 1 << " " << t[1] + 1 << "//"
        << t[1] + 1 << " " << t[2] + 1 << "//" << t[2] + 1 << "\n";
  }
}

}  // namespace kdtrace
