#pragma once
// Embree 3, the benchmark's comparator: a scene of the same triangles, and
// its queries with single rays (rtcIntersect1, rtcOccluded1) and with 4- and
// 8-wide packets (rtcIntersect4/8, rtcOccluded4/8).

#include "bench/parallel_tracer.h"
#include "scene/mesh.h"

#include <embree3/rtcore.h>

namespace kdtrace {

class EmbreeScene {
public:
  // Builds with Embree's defaults on a device of the given thread count.
  EmbreeScene(const Mesh& mesh, int threads);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  RTCScene scene() const { return scene_; }
  double buildSeconds() const { return build_seconds_; }
  // The memory the build left allocated (its BVH and the triangles as it
  // stores them, not the vertex and index buffers it was given), as
  // Embree's memory monitor reports it.
  std::size_t bvhBytes() const { return bvh_bytes_; }

private:
  RTCDevice device_;
  RTCScene scene_;
  double build_seconds_ = 0;
  std::size_t bvh_bytes_ = 0;
};

class EmbreeSingleQueries {
public:
  explicit EmbreeSingleQueries(const EmbreeScene& scene) : scene_(scene.scene()) {}
  bool nearest(const Ray& ray, Hit& hit);
  bool occluded(const Ray& ray, float t_max);

private:
  RTCScene scene_;
};

// Traces a tile in blocks of Width (4 or 8) pixels (PacketBlock), the
// shadow rays of a packet's hits as a packet again.
template <int Width>
class EmbreePacketWorker {
public:
  explicit EmbreePacketWorker(const EmbreeScene& scene) : scene_(scene.scene()) {}
  void traceTile(const Tile& tile, const Camera& camera, const CourseLighting& lighting, ImageCounts& counts);
  // The packet's nearest hits and, with shadows, its hits' shadow rays.
  void tracePacket(const PixelPacket<Width>& packet, const CourseLighting& lighting, bool shadows,
                   ImageCounts& counts);

private:
  RTCScene scene_;
};

}  // namespace kdtrace
