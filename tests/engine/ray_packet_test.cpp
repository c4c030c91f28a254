// The packets' lanes as the tracer builds them: rays transposed into lanes,
// masks from bits, and multiply-adds rounded alike in every width.

#include "geometry/ray_packet.h"
#include "geometry/simd_lanes.h"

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

// (1 + 2^-12)^2 - (1 + 2^-11) is 2^-24 exactly: rounded once (fused) it
// stays, rounded twice the product's rounding (to 1 + 2^-11) takes it to
// 0. Every width gives the same, so that the Möller-Trumbore test's paths
// agree to the bit; fused exactly where the processor has FMA.
TEST(Lanes, MultiplyAddRoundsAlikeInEveryWidth) {
  const float a = 1 + 0x1p-12f, c = 1 + 0x1p-11f;
  const float expected =
#if defined(__FMA__)
      0x1p-24f;
#else
      0.0f;
#endif
  EXPECT_EQ(multiplyAdd(Lanes1{a}, Lanes1{a}, Lanes1{-c}).v, expected);
  EXPECT_EQ(multiplySubtract(Lanes1{a}, Lanes1{a}, Lanes1{c}).v, expected);
  for (float lane : lanesOf(multiplyAdd(Lanes4::broadcast(a), Lanes4::broadcast(a), Lanes4::broadcast(-c))))
    EXPECT_EQ(lane, expected);
  for (float lane : lanesOf(multiplySubtract(Lanes8::broadcast(a), Lanes8::broadcast(a), Lanes8::broadcast(c))))
    EXPECT_EQ(lane, expected);
}

}  // namespace
}  // namespace kdtrace
