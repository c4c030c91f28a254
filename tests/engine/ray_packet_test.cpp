// The packets' lanes as the tracer builds them: rays transposed into lanes,
// and masks from bits.

#include "geometry/ray_packet.h"

#include <gtest/gtest.h>

#include <array>

namespace kdtrace {
namespace {

template <typename Lanes>
std::array<float, Lanes::kWidth> lanesOf(Lanes lanes) {
  alignas(32) std::array<float, Lanes::kWidth> values;
  lanes.store(values.data());
  return values;
}

// Ray i's six floats are 10 i + 1, ..., 10 i + 6, all different.
template <int Width>
std::array<Ray, Width> numberedRays() {
  std::array<Ray, Width> rays;
  for (int i = 0; i < Width; ++i) {
    const float base = 10.0f * static_cast<float>(i);
    rays[i] = {{base + 1, base + 2, base + 3}, {base + 4, base + 5, base + 6}};
  }
  return rays;
}

template <typename Lanes>
void expectLaneIsRay(const RayPacket<Lanes>& packet, const std::array<const Ray*, Lanes::kWidth>& rays) {
  const auto ox = lanesOf(packet.ox), oy = lanesOf(packet.oy), oz = lanesOf(packet.oz);
  const auto dx = lanesOf(packet.dx), dy = lanesOf(packet.dy), dz = lanesOf(packet.dz);
  for (int i = 0; i < Lanes::kWidth; ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(ox[i], rays[i]->origin.x);
    EXPECT_EQ(oy[i], rays[i]->origin.y);
    EXPECT_EQ(oz[i], rays[i]->origin.z);
    EXPECT_EQ(dx[i], rays[i]->direction.x);
    EXPECT_EQ(dy[i], rays[i]->direction.y);
    EXPECT_EQ(dz[i], rays[i]->direction.z);
  }
}

TEST(RayPacket, FourRaysGoToTheirLanes) {
  const auto rays = numberedRays<4>();
  const std::array<const Ray*, 4> in_order{&rays[0], &rays[1], &rays[2], &rays[3]};
  expectLaneIsRay(gatherRays(in_order), in_order);
  // A lane may repeat another lane's ray (the tracer's inactive lanes do).
  const std::array<const Ray*, 4> repeated{&rays[2], &rays[2], &rays[0], &rays[3]};
  expectLaneIsRay(gatherRays(repeated), repeated);
}

TEST(RayPacket, EightRaysGoToTheirLanes) {
  const auto rays = numberedRays<8>();
  std::array<const Ray*, 8> lanes;
  for (int i = 0; i < 8; ++i) lanes[i] = &rays[7 - i];
  expectLaneIsRay(gatherRays(lanes), lanes);
}

template <typename Lanes>
void expectMasksFromBits() {
  for (int bits = 0; bits < 1 << Lanes::kWidth; ++bits) {
    SCOPED_TRACE(bits);
    EXPECT_EQ(Lanes::fromBits(bits).mask(), bits);
  }
}

TEST(RayPacket, MasksFromBitsSetExactlyTheirLanes) {
  expectMasksFromBits<Lanes4>();
  expectMasksFromBits<Lanes8>();
}

}  // namespace
}  // namespace kdtrace
