#include "scene/weld.h"

#include <algorithm>
#include <numeric>

namespace kdtrace {
namespace {

// For every vertex of the soup, the index of the first vertex (in order of
// x) within tolerance of it: a sweep over the vertices sorted by x, which
// only compares neighbours whose x differ by less than the tolerance.
std::vector<std::uint32_t> representatives(const std::vector<Vec3>& points,
                                           float tolerance) {
  std::vector<std::uint32_t> order(points.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return points[a].x < points[b].x;
  });
  std::vector<std::uint32_t> representative(points.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    const Vec3& p = points[order[i]];
    representative[order[i]] = order[i];
    for (std::size_t j = i; j-- > 0 && p.x - points[order[j]].x < tolerance;) {
      Vec3 d = p - points[order[j]];
      if (dot(d, d) < tolerance * tolerance) {
        representative[order[i]] = representative[order[j]];
        break;
      }
    }
  }
  return representative;
}

}  // namespace

Mesh weldVertices(const Mesh& soup, float tolerance) {
  std::vector<std::uint32_t> representative = representatives(soup.positions, tolerance);
  // Number the representatives in order of first appearance.
  constexpr std::uint32_t unassigned = ~0u;
  std::vector<std::uint32_t> welded_index(soup.positions.size(), unassigned);
  Mesh mesh;
  for (std::size_t i = 0; i < soup.positions.size(); ++i) {
    std::uint32_t r = representative[i];
    if (welded_index[r] == unassigned) {
      welded_index[r] = static_cast<std::uint32_t>(mesh.positions.size());
      mesh.positions.push_back(soup.positions[r]);
      mesh.normals.push_back(Vec3());
    }
    welded_index[i] = welded_index[r];
    mesh.normals[welded_index[i]] += soup.normals[i];
  }
  for (Vec3& n : mesh.normals) n = normalize(n);
  for (const auto& triangle : soup.triangles) {
    std::array<std::uint32_t, 3> t = {welded_index[triangle[0]],
                                      welded_index[triangle[1]],
                                      welded_index[triangle[2]]};
    if (t[0] != t[1] && t[1] != t[2] && t[2] != t[0]) mesh.triangles.push_back(t);
  }
  return mesh;
}

}  // namespace kdtrace
