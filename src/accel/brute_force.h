#pragma once
// The reference accelerator: every ray tests every triangle, in order.
// Every other accelerator must give exactly its answers.

#include "accel/trace_counters.h"
#include "geometry/ray.h"
#include "geometry/triangle_intersection.h"
#include "scene/mesh.h"

#include <limits>

namespace kdtrace {

class BruteForce {
public:
  explicit BruteForce(const Mesh& mesh) : mesh_(mesh) {}

  // The nearest hit with t <= t_max; a later triangle at exactly the same t
  // wins, as in the course's optimised loop.
  bool nearestHit(const Ray& ray, Hit& nearest, TraceCounters& counters,
                  float t_max = std::numeric_limits<float>::infinity()) const {
    bool found = false;
    for (std::uint32_t i = 0; i < mesh_.triangles.size(); ++i) {
      ++counters.intersection_tests;
      if (intersectTriangle(ray, mesh_.vertex(i, 0), mesh_.vertex(i, 1),
                            mesh_.vertex(i, 2), t_max, nearest)) {
        ++counters.intersections_found;
        nearest.triangle = i;
        t_max = nearest.t;
        found = true;
      }
    }
    return found;
  }

  // Whether any triangle meets the ray at 0 <= t <= t_max; stops at the first.
  bool occluded(const Ray& ray, float t_max, TraceCounters& counters) const {
    Hit hit;
    for (std::uint32_t i = 0; i < mesh_.triangles.size(); ++i) {
      ++counters.intersection_tests;
      if (intersectTriangle(ray, mesh_.vertex(i, 0), mesh_.vertex(i, 1),
                            mesh_.vertex(i, 2), t_max, hit)) {
        ++counters.intersections_found;
        return true;
      }
    }
    return false;
  }

private:
  const Mesh& mesh_;
};

}  // namespace kdtrace
