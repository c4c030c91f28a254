#pragma once
// Renders a mesh with the course's camera and lighting through an
// accelerator, counting the work done.

#include "accel/trace_counters.h"
#include "render/course_camera.h"
#include "render/course_shading.h"
#include "render/image.h"

#include <cstdint>

namespace kdtrace {

struct RenderStatistics {
  std::uint64_t primary_rays = 0;
  std::uint64_t shadow_rays = 0;
  std::uint64_t hits = 0;
  std::uint64_t occluded = 0;
  TraceCounters counters;
  double trace_seconds = 0;
};

// Traces one primary ray per pixel, column by column as the course does,
// and one shadow ray per hit. Accelerator needs nearestHit and occluded.
template <typename Accelerator>
Image render(const Mesh& mesh, const Accelerator& accelerator, int width, int height,
             RenderStatistics& statistics) {
  Image image(width, height);
  CourseCamera camera(width, height);
  CourseLighting lighting;
  for (int x = 0; x < width; ++x) {
    for (int y = 0; y < height; ++y) {
      Ray ray = camera.primaryRay(x, y);
      ++statistics.primary_rays;
      Hit hit;
      if (!accelerator.nearestHit(ray, hit, statistics.counters)) continue;
      ++statistics.hits;
      ++statistics.shadow_rays;
      bool in_shadow = accelerator.occluded(lighting.shadowRay(ray, hit), 1.0f, statistics.counters);
      statistics.occluded += in_shadow;
      image.set(x, y, lighting.shade(mesh, ray, hit, in_shadow));
    }
  }
  return image;
}

}  // namespace kdtrace
