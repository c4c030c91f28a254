#pragma once
// The engine's packets in the benchmark: a tile in blocks of 4 or 8 pixels
// (PacketBlock), the shadow rays of a packet's hits as a packet again, as the
// Embree packet worker does.

#include "accel/kd/kd_packet_tracer.h"
#include "bench/parallel_tracer.h"

namespace kdtrace {

template <typename Lanes, typename Test>
class EnginePacketWorker {
public:
  explicit EnginePacketWorker(const KdAccelerator& accelerator) : tracer_(accelerator) {}

  void traceTile(const Tile& tile, const Camera& camera, const CourseLighting& lighting, ImageCounts& counts) {
    forEachPacket<Lanes::kWidth>(tile, camera, [&](const PixelPacket<Lanes::kWidth>& packet) {
      tracePacket(packet, lighting, true, counts);
    });
  }

  // The packet's nearest hits and, with shadows, its hits' shadow rays as a
  // packet again.
  void tracePacket(const PixelPacket<Lanes::kWidth>& packet, const CourseLighting& lighting, bool shadows,
                   ImageCounts& counts) {
    constexpr int kWidth = Lanes::kWidth;
    std::array<Ray, kWidth> shadow_rays;
    std::array<bool, kWidth> found{}, shadowed{};
    std::array<Hit, kWidth> hits;
    std::array<float, kWidth> light_end;
    tracer_.nearest(packet.rays, packet.active, found, hits);
    for (int i = 0; i < kWidth; ++i) {
      found[i] = found[i] && packet.active[i];
      counts.hits += found[i];
    }
    if (!shadows) return;
    for (int i = 0; i < kWidth; ++i) {
      shadow_rays[i] = lighting.shadowRay(packet.rays[i], hits[i]);
      light_end[i] = 1.0f;
    }
    tracer_.occluded(shadow_rays, found, light_end, shadowed);
    for (int i = 0; i < kWidth; ++i) counts.occluded += found[i] && shadowed[i];
  }

private:
  KdPacketTracer<Lanes, Test> tracer_;
};

}  // namespace kdtrace
