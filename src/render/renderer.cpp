#include "render/renderer.h"

#include "render/tile_pool.h"

#include <chrono>
#include <limits>

namespace kdtrace {
namespace {

std::uint32_t heatOf(Heatmap kind, const TraceCounts& before, const TraceCounts& after) {
  if (kind == Heatmap::tests)
    return static_cast<std::uint32_t>(after.intersection_tests - before.intersection_tests);
  return static_cast<std::uint32_t>(after.traversal_steps - before.traversal_steps);
}

// One thread's share of a render: its query contexts and its figures.
template <bool Counting>
struct RenderState {
  QueryContext<Counting> primary, shadow;
  RenderStatistics statistics;
};

template <typename Test, bool Counting, typename Structure>
void traceTile(const Tile& tile, const Mesh& mesh, const Structure& structure, const Camera& camera,
               const CourseLighting& lighting, const RenderSettings& settings, RenderState<Counting>& state,
               RenderResult& result) {
  const float infinity = std::numeric_limits<float>::infinity();
  for (int x = tile.x0; x < tile.x1; ++x) {
    for (int y = tile.y0; y < tile.y1; ++y) {
      // The pixel's work, for the heatmap only.
      TraceCounts before;
      if (!result.heat.empty()) {
        before = state.primary.counter.counts;
        before += state.shadow.counter.counts;
      }
      const Ray ray = camera.primaryRay(x, y);
      Hit hit;
      if (structure.template nearestHit<Test>(ray, infinity, hit, state.primary)) {
        ++state.statistics.hits;
        // The shadow ray starts where the hit was found (trees with ropes).
        state.shadow.last_hit_node = state.primary.last_hit_node;
        bool in_shadow = structure.template occluded<Test>(lighting.shadowRay(ray, hit), 1.0f, state.shadow);
        state.statistics.occluded += in_shadow;
        result.image.set(x, y, lighting.shade(mesh, ray, hit, in_shadow));
      }
      if (!result.heat.empty()) {
        TraceCounts after = state.primary.counter.counts;
        after += state.shadow.counter.counts;
        result.heat[static_cast<std::size_t>(y) * settings.width + x] = heatOf(settings.heatmap, before, after);
      }
    }
  }
}

template <typename Test, bool Counting, typename Structure>
void renderWith(const Mesh& mesh, const Structure& structure, const Camera& camera,
                const CourseLighting& lighting, const RenderSettings& settings, RenderResult& result) {
  auto states = forEachTile(
      settings.width, settings.height, settings.threads,
      [&] {
        return RenderState<Counting>{structure.template makeContext<Counting>(),
                                     structure.template makeContext<Counting>(), RenderStatistics()};
      },
      [&](const Tile& tile, RenderState<Counting>& state) {
        traceTile<Test>(tile, mesh, structure, camera, lighting, settings, state, result);
      },
      settings.progress);
  RenderStatistics& statistics = result.statistics;
  for (const RenderState<Counting>& state : states) {
    statistics.hits += state.statistics.hits;
    statistics.occluded += state.statistics.occluded;
    statistics.primary += state.primary.counter.counts;
    statistics.shadow += state.shadow.counter.counts;
  }
  statistics.primary_rays = std::uint64_t(settings.width) * std::uint64_t(settings.height);
  statistics.shadow_rays = statistics.hits;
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
