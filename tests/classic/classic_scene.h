#pragma once
// Scenes for the classic program's unit tests, as its Triangle<FLOAT>s, and
// the brute-force reference search the k-d tree must agree with.

#include "../../classic/kdtree.h"
#include "scene/mesh.h"

#include <memory>
#include <random>
#include <vector>

namespace classic_test {

typedef Vector<FLOAT, 3> Vec;

// Owns the triangles and hands out the pointers the tree is built from.
struct TriangleSet {
  std::vector<std::unique_ptr<Triangle<FLOAT>>> storage;
  std::vector<Triangle<FLOAT>*> pointers;

  void add(const Vec& a, const Vec& b, const Vec& c) {
    Vec n(0, 1, 0);
    storage.push_back(std::make_unique<Triangle<FLOAT>>(a, b, c, n, n, n));
    pointers.push_back(storage.back().get());
  }
};

inline Vec toClassic(const kdtrace::Vec3& v) { return Vec(v.x, v.y, v.z); }

inline TriangleSet fromMesh(const kdtrace::Mesh& mesh) {
  TriangleSet set;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
    set.add(toClassic(mesh.vertex(i, 0)), toClassic(mesh.vertex(i, 1)),
            toClassic(mesh.vertex(i, 2)));
  return set;
}

// The course's brute-force loop with the optimised test: every triangle in
// order, a later one winning at equal t.
inline bool bruteForceNearest(const std::vector<Triangle<FLOAT>*>& triangles, const Vec& eye,
                              const Vec& direction, Triangle<FLOAT>*& nearest, FLOAT& t) {
  FLOAT minimum_t = INFINITY, u, v, t_i;
  bool found = false;
  for (Triangle<FLOAT>* triangle : triangles) {
    if (triangle->intersects(eye, direction, t_i, u, v, minimum_t)) {
      found = true;
      minimum_t = t = t_i;
      nearest = triangle;
    }
  }
  return found;
}

inline Vec randomPoint(std::mt19937& random, const Vec& low, const Vec& high) {
  Vec p;
  for (unsigned axis = 0; axis < 3; ++axis)
    p[axis] = std::uniform_real_distribution<FLOAT>(low[axis], high[axis])(random);
  return p;
}

inline Vec randomDirection(std::mt19937& random) {
  std::normal_distribution<FLOAT> normal;
  Vec d(normal(random), normal(random), normal(random));
  return d.squaredLength() > 0 ? d.normalized() : Vec(1, 0, 0);
}

}  // namespace classic_test
