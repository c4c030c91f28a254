#pragma once
// Renders a mesh through an accelerator: one primary ray per pixel and one
// shadow ray per hit, shaded with the course's lighting, in tiles on a pool
// of threads (each pixel's rays are independent, so the order changes
// neither the image nor a single count). Counting is a compile-time choice
// inside, so that an uncounted render runs without it.

#include "accel/accelerator.h"
#include "geometry/triangle_tests.h"
#include "render/camera.h"
#include "render/course_shading.h"
#include "render/image.h"

#include <functional>
#include <vector>

namespace kdtrace {

struct RenderStatistics {
  std::uint64_t primary_rays = 0;
  std::uint64_t shadow_rays = 0;
  std::uint64_t hits = 0;
  std::uint64_t occluded = 0;
  TraceCounts primary;  // the work of the primary rays
  TraceCounts shadow;   // the work of the shadow rays
  double trace_seconds = 0;

  TraceCounts total() const {
    TraceCounts sum = primary;
    sum += shadow;
    return sum;
  }
};

enum class Heatmap { none, tests, steps };

struct RenderSettings {
  int width = 256;
  int height = 256;
  int threads = 1;
  TriangleTestKind test = TriangleTestKind::optimized;
  bool counting = true;
  Heatmap heatmap = Heatmap::none;  // needs counting
  // Called after each tile with the fraction done (may be empty).
  std::function<void(double)> progress;
};

struct RenderResult {
  Image image{0, 0};
  RenderStatistics statistics;
  // Per pixel, row by row: the intersection tests or traversal steps of its
  // primary and shadow ray (empty without a heatmap).
  std::vector<std::uint32_t> heat;
};

RenderResult render(const Mesh& mesh, const Accelerator& accelerator, const Camera& camera,
                    const CourseLighting& lighting, const RenderSettings& settings);

}  // namespace kdtrace
