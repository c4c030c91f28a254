#pragma once
// Traces the benchmark's image: one primary ray per pixel and one shadow ray
// per hit, as the course's ray tracer does, on a pool of threads taking
// 16 x 16 tiles from a shared counter. Each thread has its own worker (its
// query context, mailbox and counts), padded to a cache line of its own so
// that no two threads ever write to the same line.

#include "render/camera.h"
#include "render/course_shading.h"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

namespace kdtrace {

struct ImageCounts {
  std::uint64_t hits = 0;
  std::uint64_t occluded = 0;
};

constexpr int kTileSize = 16;

// A tile of pixels: [x0, x1) x [y0, y1).
struct Tile {
  int x0, y0, x1, y1;
};

inline std::vector<Tile> imageTiles(int width, int height) {
  std::vector<Tile> tiles;
  for (int y = 0; y < height; y += kTileSize)
    for (int x = 0; x < width; x += kTileSize)
      tiles.push_back({x, y, std::min(x + kTileSize, width), std::min(y + kTileSize, height)});
  return tiles;
}

// make_worker() gives each thread a worker with
//   void traceTile(const Tile&, const Camera&, const CourseLighting&, ImageCounts&)
template <typename MakeWorker>
ImageCounts traceImage(const Camera& camera, const CourseLighting& lighting, int width, int height,
                       int threads, MakeWorker make_worker) {
  const std::vector<Tile> tiles = imageTiles(width, height);
  struct alignas(64) PerThread {
    ImageCounts counts;
  };
  std::vector<PerThread> per_thread(static_cast<std::size_t>(threads));
  std::atomic<std::size_t> next{0};
  auto work = [&](int thread) {
    auto worker = make_worker();
    ImageCounts counts;
    for (std::size_t t; (t = next.fetch_add(1, std::memory_order_relaxed)) < tiles.size();)
      worker.traceTile(tiles[t], camera, lighting, counts);
    per_thread[static_cast<std::size_t>(thread)].counts = counts;
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(work, i);
  work(0);
  for (std::thread& t : pool) t.join();
  ImageCounts total;
  for (const PerThread& p : per_thread) {
    total.hits += p.counts.hits;
    total.occluded += p.counts.occluded;
  }
  return total;
}

// The single-ray worker for anything with nearest(ray, hit) and
// occluded(ray, t_max).
template <typename Queries>
struct SingleRayWorker {
  Queries queries;

  void traceTile(const Tile& tile, const Camera& camera, const CourseLighting& lighting, ImageCounts& counts) {
    for (int x = tile.x0; x < tile.x1; ++x) {
      for (int y = tile.y0; y < tile.y1; ++y) {
        const Ray ray = camera.primaryRay(x, y);
        Hit hit;
        if (!queries.nearest(ray, hit)) continue;
        ++counts.hits;
        counts.occluded += queries.occluded(lighting.shadowRay(ray, hit), 1.0f);
      }
    }
  }
};

}  // namespace kdtrace
