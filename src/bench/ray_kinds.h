#pragma once
// The benchmark's image split by kind of ray (kdtrace bench --by-kind), so
// that a system's time can be laid to the rays that cost it: single
// primary rays that miss the scene's box, that enter it and miss, that
// hit, and the shadow rays of the hits, unoccluded or occluded; packets'
// primary rays and their shadow rays. A shadow ray (or packet) is traced
// right after its primary, as in the image (a tree with ropes starts it
// where the primary's hit was found); its time is the pair's less the
// primary's.

#include "bench/parallel_tracer.h"
#include "geometry/bounds3.h"
#include "render/camera.h"
#include "render/course_shading.h"
#include "render/tile_pool.h"

#include <chrono>
#include <cstddef>
#include <limits>
#include <vector>

namespace kdtrace {

// The primary rays of each kind, each kind in the image's order (the tiles'
// order, a tile's pixels as the bench's single-ray workers take them).
struct RayKinds {
  std::vector<Ray> missing_box, missing_inside, hitting;
  // Of the hitting rays, those whose shadow ray reaches the light, and
  // those whose shadow ray is occluded.
  std::vector<Ray> lit, shadowed;
};

// The kinds as queries (anything with nearest(ray, hit) and occluded(ray,
// t_max)) answer them.
template <typename Queries>
RayKinds classifyRays(const Camera& camera, const CourseLighting& lighting, int size, const Bounds3& scene_box,
                      Queries& queries) {
  RayKinds kinds;
  for (const Tile& tile : imageTiles(size, size)) {
    forEachPixel(tile, camera, [&](const Ray& ray) {
      float t_enter, t_exit;
      Hit hit;
      if (!scene_box.intersect(ray, std::numeric_limits<float>::infinity(), t_enter, t_exit)) {
        kinds.missing_box.push_back(ray);
      } else if (!queries.nearest(ray, hit)) {
        kinds.missing_inside.push_back(ray);
      } else {
        kinds.hitting.push_back(ray);
        (queries.occluded(lighting.shadowRay(ray, hit), 1.0f) ? kinds.shadowed : kinds.lit).push_back(ray);
      }
    });
  }
  return kinds;
}

// The image's packets of Width rays (PacketBlock), in the tiles' order.
template <int Width>
std::vector<PixelPacket<Width>> imagePackets(const Camera& camera, int size) {
  std::vector<PixelPacket<Width>> packets;
  for (const Tile& tile : imageTiles(size, size))
    forEachPacket<Width>(tile, camera, [&](const PixelPacket<Width>& packet) { packets.push_back(packet); });
  return packets;
}

// The seconds work() takes.
template <typename Work>
double secondsFor(Work work) {
  const auto start = std::chrono::steady_clock::now();
  work();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Seconds to trace the rays' nearest hits and, with shadows, each hit's
// shadow ray right after it.
template <typename Queries>
double traceKind(Queries& queries, const std::vector<Ray>& rays, const CourseLighting& lighting, bool shadows) {
  return secondsFor([&] {
    for (const Ray& ray : rays) {
      Hit hit;
      if (queries.nearest(ray, hit) && shadows) queries.occluded(lighting.shadowRay(ray, hit), 1.0f);
    }
  });
}

// Seconds for a packet worker (tracePacket) to trace the packets and, with
// shadows, each packet's shadow rays right after it.
template <typename Worker, typename Packet>
double tracePackets(Worker& worker, const std::vector<Packet>& packets, const CourseLighting& lighting, bool shadows) {
  ImageCounts counts;
  return secondsFor([&] {
    for (const Packet& packet : packets) worker.tracePacket(packet, lighting, shadows, counts);
  });
}

}  // namespace kdtrace
