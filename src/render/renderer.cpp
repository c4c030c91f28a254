#include "render/renderer.h"

#include <chrono>

namespace kdtrace {
namespace {

std::uint32_t heatOf(Heatmap kind, const TraceCounts& before, const TraceCounts& after) {
  if (kind == Heatmap::tests)
    return static_cast<std::uint32_t>(after.intersection_tests - before.intersection_tests);
  return static_cast<std::uint32_t>(after.traversal_steps - before.traversal_steps);
}

template <typename Test, bool Counting, typename Structure>
void renderWith(const Mesh& mesh, const Structure& structure, const Camera& camera,
                const CourseLighting& lighting, const RenderSettings& settings, RenderResult& result) {
  RenderStatistics& statistics = result.statistics;
  QueryContext<Counting> primary = structure.template makeContext<Counting>();
  QueryContext<Counting> shadow = structure.template makeContext<Counting>();
  const float infinity = std::numeric_limits<float>::infinity();
  for (int x = 0; x < settings.width; ++x) {
    for (int y = 0; y < settings.height; ++y) {
      TraceCounts before = primary.counter.counts;
      before += shadow.counter.counts;
      const Ray ray = camera.primaryRay(x, y);
      Hit hit;
      if (structure.template nearestHit<Test>(ray, infinity, hit, primary)) {
        ++statistics.hits;
        bool in_shadow = structure.template occluded<Test>(lighting.shadowRay(ray, hit), 1.0f, shadow);
        statistics.occluded += in_shadow;
        result.image.set(x, y, lighting.shade(mesh, ray, hit, in_shadow));
      }
      if (!result.heat.empty()) {
        TraceCounts after = primary.counter.counts;
        after += shadow.counter.counts;
        result.heat[static_cast<std::size_t>(y) * settings.width + x] =
            heatOf(settings.heatmap, before, after);
      }
    }
    if (settings.progress) settings.progress(double(x + 1) / settings.width);
  }
  statistics.primary_rays = std::uint64_t(settings.width) * std::uint64_t(settings.height);
  statistics.shadow_rays = statistics.hits;
  statistics.primary = primary.counter.counts;
  statistics.shadow = shadow.counter.counts;
}

}  // namespace

RenderResult render(const Mesh& mesh, const Accelerator& accelerator, const Camera& camera,
                    const CourseLighting& lighting, const RenderSettings& settings) {
  RenderResult result;
  result.image = Image(settings.width, settings.height);
  if (settings.heatmap != Heatmap::none)
    result.heat.assign(std::size_t(settings.width) * std::size_t(settings.height), 0);
  const bool counting = settings.counting || settings.heatmap != Heatmap::none;
  auto start = std::chrono::steady_clock::now();
  std::visit(
      [&](const auto& structure) {
        withTriangleTest(settings.test, [&](auto test) {
          using Test = decltype(test);
          if (counting)
            renderWith<Test, true>(mesh, structure, camera, lighting, settings, result);
          else
            renderWith<Test, false>(mesh, structure, camera, lighting, settings, result);
        });
      },
      accelerator);
  result.statistics.trace_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace kdtrace
