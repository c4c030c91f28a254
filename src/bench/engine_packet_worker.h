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
    constexpr int kWidth = Lanes::kWidth;
    using Block = PacketBlock<kWidth>;
    for (int x0 = tile.x0; x0 < tile.x1; x0 += Block::kColumns) {
      for (int y0 = tile.y0; y0 < tile.y1; y0 += Block::kRows) {
        std::array<Ray, kWidth> rays, shadows;
        std::array<bool, kWidth> active, found{}, shadowed{};
        std::array<Hit, kWidth> hits;
        std::array<float, kWidth> light_end;
        for (int i = 0; i < kWidth; ++i) {
          int x, y;
          active[i] = Block::pixel(tile, x0, y0, i, x, y);
          rays[i] = camera.primaryRay(x, y);
        }
        tracer_.nearest(rays, active, found, hits);
        for (int i = 0; i < kWidth; ++i) {
          found[i] = found[i] && active[i];
          counts.hits += found[i];
          shadows[i] = lighting.shadowRay(rays[i], hits[i]);
          light_end[i] = 1.0f;
        }
        tracer_.occluded(shadows, found, light_end, shadowed);
        for (int i = 0; i < kWidth; ++i) counts.occluded += found[i] && shadowed[i];
      }
    }
  }

private:
  KdPacketTracer<Lanes, Test> tracer_;
};

}  // namespace kdtrace
