// Packets of four and of eight rays answer exactly as single rays do, with
// the course's optimised test and with Möller-Trumbore's: the same
// triangle at the same t, the same any-hit answers, for packets that agree
// in their directions' signs (the packet path) and for those that do not
// (which drop to single rays).

#include "accel/kd/kd_builder.h"
#include "accel/kd/kd_packet_tracer.h"
#include "engine/test_scenes.h"

#include <gtest/gtest.h>

namespace kdtrace::testing {
namespace {

// Packets of rays whose directions share the signs of a random direction,
// from random points around the scene; every fourth packet random rays.
template <int kWidth>
std::vector<std::array<Ray, kWidth>> packets(const TriangleSoup& soup, int count, unsigned seed) {
  std::mt19937 random(seed);
  std::vector<Ray> incoherent = differentialRays(soup, std::size_t(count) * kWidth, seed);
  const Bounds3 box = finiteBox(soup);
  const Bounds3 around(box.lo - box.extent() * 0.3f, box.hi + box.extent() * 0.3f);
  std::vector<std::array<Ray, kWidth>> result;
  for (int p = 0; p < count; ++p) {
    std::array<Ray, kWidth> packet;
    const Vec3 base = randomDirection(random), target = randomPoint(random, box);
    for (int i = 0; i < kWidth; ++i) {
      if (p % 4 == 3) {
        packet[i] = incoherent[std::size_t(p) * kWidth + i];
        continue;
      }
      Vec3 d = base;
      for (int axis = 0; axis < 3; ++axis) d[axis] *= std::uniform_real_distribution<float>(0.8f, 1.2f)(random);
      Vec3 origin = p % 4 == 0 ? target - d * (length(box.extent()) + 1) : randomPoint(random, around);
      packet[i] = {origin, d};
    }
    result.push_back(packet);
  }
  return result;
}

template <typename Lanes, typename Test>
void expectPacketsAnswerAsSingleRays() {
  constexpr int kWidth = Lanes::kWidth;
  int coherent_packets = 0;
  for (const NamedScene& scene : differentialScenes()) {
    for (const KdTreeOptions& options : allKdVariants()) {
      if (options.bounds != ChildBounds::cell || options.traversal != Traversal::ordered) continue;
      const KdAccelerator tree(scene.soup, buildKdTree(scene.soup, options));
      KdPacketTracer<Lanes, Test> tracer(tree);
      auto context = tree.makeContext<false>();
      int mismatches = 0;
      for (const auto& packet : packets<kWidth>(scene.soup, 400, 3)) {
        std::array<bool, kWidth> active, found{}, occluded{};
        std::array<Hit, kWidth> hits;
        std::array<float, kWidth> t_max;
        for (int i = 0; i < kWidth; ++i) {
          active[i] = i != kWidth - 3;  // one lane left out
          t_max[i] = i % 2 ? 1.0f : 3.0f;
        }
        bool same_signs = true;
        for (int axis = 0; axis < 3; ++axis)
          for (int i = 1; i < kWidth; ++i)
            same_signs = same_signs && (packet[i].direction[axis] > 0) == (packet[0].direction[axis] > 0);
        coherent_packets += same_signs;
        tracer.nearest(packet, active, found, hits);
        tracer.occluded(packet, active, t_max, occluded);
        for (int i = 0; i < kWidth && mismatches < 5; ++i) {
          if (!active[i]) continue;
          Hit hit;
          bool expected = tree.nearestHit<Test>(packet[i], std::numeric_limits<float>::infinity(), hit, context);
          bool expected_occluded = tree.occluded<Test>(packet[i], t_max[i], context);
          bool same = found[i] == expected && occluded[i] == expected_occluded &&
                      (!expected || (hits[i].triangle == hit.triangle && hits[i].t == hit.t &&
                                     hits[i].u == hit.u && hits[i].v == hit.v));
          if (!same) {
            ++mismatches;
            ADD_FAILURE() << scene.name << ", " << describe(options) << ", lane " << i << ": packet " << found[i]
                          << " " << hits[i].triangle << " t " << hits[i].t << " occluded " << occluded[i]
                          << "; single " << expected << " " << hit.triangle << " t " << hit.t << " occluded "
                          << expected_occluded;
          }
        }
      }
    }
  }
  EXPECT_GT(coherent_packets, 1000);
}

TEST(KdPackets, FourLanesAnswerExactlyAsSingleRays) { expectPacketsAnswerAsSingleRays<Lanes4, OptimizedTest>(); }
TEST(KdPackets, EightLanesAnswerExactlyAsSingleRays) { expectPacketsAnswerAsSingleRays<Lanes8, OptimizedTest>(); }
// Single rays test the leaf blocks, packets one triangle at a time.
TEST(KdPackets, FourLanesAnswerExactlyAsSingleRaysWithMollerTrumbore) {
  expectPacketsAnswerAsSingleRays<Lanes4, MollerTrumboreTest>();
}
TEST(KdPackets, EightLanesAnswerExactlyAsSingleRaysWithMollerTrumbore) {
  expectPacketsAnswerAsSingleRays<Lanes8, MollerTrumboreTest>();
}

}  // namespace
}  // namespace kdtrace::testing
