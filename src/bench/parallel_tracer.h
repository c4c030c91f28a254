#pragma once
// Traces the benchmark's image: one primary ray per pixel and one shadow ray
// per hit, as the course's ray tracer does, on the tile pool.

#include "render/camera.h"
#include "render/course_shading.h"
#include "render/tile_pool.h"

#include <array>
#include <cstdint>

namespace kdtrace {

struct ImageCounts {
  std::uint64_t hits = 0;
  std::uint64_t occluded = 0;
};

// The pixels of a packet of Width rays: a block two columns wide (2 x 2 or
// 2 x 4), more alike in direction than a column of Width. lane i lies at
// (x0 + i / rows, y0 + i % rows).
template <int Width>
struct PacketBlock {
  static constexpr int kColumns = 2, kRows = Width / kColumns;

  // The lane's pixel, and whether it lies in the tile (a lane outside
  // repeats the block's first pixel, inactive).
  static bool pixel(const Tile& tile, int x0, int y0, int lane, int& x, int& y) {
    x = x0 + lane / kRows;
    y = y0 + lane % kRows;
    const bool inside = x < tile.x1 && y < tile.y1;
    if (!inside) x = x0, y = y0;
    return inside;
  }
};

// A packet's primary rays, and which of its lanes lie in the tile.
template <int Width>
struct PixelPacket {
  std::array<Ray, Width> rays;
  std::array<bool, Width> active;
};

// trace(ray) for each pixel's primary ray of the tile, column by column,
// as the single-ray workers take them.
template <typename Trace>
void forEachPixel(const Tile& tile, const Camera& camera, Trace trace) {
  for (int x = tile.x0; x < tile.x1; ++x)
    for (int y = tile.y0; y < tile.y1; ++y) trace(camera.primaryRay(x, y));
}

// trace(packet) for each of the tile's packets (PacketBlock), in order.
template <int Width, typename Trace>
void forEachPacket(const Tile& tile, const Camera& camera, Trace trace) {
  using Block = PacketBlock<Width>;
  for (int x0 = tile.x0; x0 < tile.x1; x0 += Block::kColumns) {
    for (int y0 = tile.y0; y0 < tile.y1; y0 += Block::kRows) {
      PixelPacket<Width> packet;
      for (int i = 0; i < Width; ++i) {
        int x, y;
        packet.active[i] = Block::pixel(tile, x0, y0, i, x, y);
        packet.rays[i] = camera.primaryRay(x, y);
      }
      trace(packet);
    }
  }
}

// make_worker() gives each thread a worker with
//   void traceTile(const Tile&, const Camera&, const CourseLighting&, ImageCounts&)
template <typename MakeWorker>
ImageCounts traceImage(const Camera& camera, const CourseLighting& lighting, int width, int height,
                       int threads, MakeWorker make_worker) {
  using Worker = decltype(make_worker());
  struct State {
    Worker worker;
    ImageCounts counts;
  };
  auto states = forEachTile(
      width, height, threads, [&] { return State{make_worker(), ImageCounts()}; },
      [&](const Tile& tile, State& state) { state.worker.traceTile(tile, camera, lighting, state.counts); });
  ImageCounts total;
  for (const State& s : states) {
    total.hits += s.counts.hits;
    total.occluded += s.counts.occluded;
  }
  return total;
}

// The single-ray worker for anything with nearest(ray, hit) and
// occluded(ray, t_max).
template <typename Queries>
struct SingleRayWorker {
  Queries queries;

  void traceTile(const Tile& tile, const Camera& camera, const CourseLighting& lighting, ImageCounts& counts) {
    forEachPixel(tile, camera, [&](const Ray& ray) {
      Hit hit;
      if (!queries.nearest(ray, hit)) return;
      ++counts.hits;
      counts.occluded += queries.occluded(lighting.shadowRay(ray, hit), 1.0f);
    });
  }
};

}  // namespace kdtrace
