#pragma once
// A ray against a leaf's blocks (KdTreeOptions::leaf_block_width): one SIMD
// Möller-Trumbore test per block, the hits of a block then taken in lane
// order, as the triangles would be one by one, so that the answer is the
// one-by-one test's, bit for bit: a lane whose hit lies beyond one found
// before it in the block is passed over. Single rays and the packets'
// parted rays both test leaves so.

#include "accel/kd/kd_tree.h"
#include "geometry/moller_trumbore_test.h"

#include <algorithm>

namespace kdtrace {

// Calls with_blocks(Lanes4{}) or with_blocks(Lanes8{}) for a tree with leaf
// blocks of that width, without_blocks() for a tree without.
template <typename WithBlocks, typename WithoutBlocks>
decltype(auto) withLeafBlockLanes(const KdTree& tree, WithBlocks with_blocks, WithoutBlocks without_blocks) {
  switch (tree.options.leaf_block_width) {
    case 4: return with_blocks(Lanes4());
    case 8: return with_blocks(Lanes8());
    default: return without_blocks();
  }
}

// The run's triangles (a leaf's: beginning a block) against the ray with
// its nearest hit so far (found, nearest, t_max, which it updates). True
// for an any-hit query once a triangle is hit. counter takes tests(n) and
// found() (Counter<Enabled>).
template <typename Lanes, bool AnyHit, typename Counter>
bool testLeafBlocks(const KdTree& tree, TriangleRun run, const MollerTrumboreTest::Prepared& ray, float& t_max,
                    bool& found, Hit& nearest, Counter& counter) {
  constexpr std::uint32_t kWidth = Lanes::kWidth;
  const auto& blocks = tree.leafBlocks(Lanes());
  const std::uint32_t end = run.first + run.count;
  for (std::uint32_t first = run.first; first < end; first += kWidth) {
    counter.tests(std::min(kWidth, end - first));
    // A hit lane's triangle index lies in another array, a line the caches
    // seldom hold on large scenes; asked for only once the block's test
    // has found the hit, its miss stalled the trace (the 1.6 M teapot's
    // single rays 0.92 to 0.94 of the time with it fetched here, with the
    // block). Any-hit queries never read it.
    if (!AnyHit) __builtin_prefetch(&tree.triangle_indices[first]);
    Lanes t, u, v;
    const int mask = blocks[first / kWidth].intersect(ray.lanes(Lanes()), t_max, t, u, v);
    if (mask == 0) continue;
    if (AnyHit) {
      counter.found();
      found = true;
      return true;
    }
    alignas(32) float ts[kWidth], us[kWidth], vs[kWidth];
    t.store(ts);
    u.store(us);
    v.store(vs);
    // The hit lanes in order, one bit at a time.
    for (unsigned lanes = static_cast<unsigned>(mask); lanes != 0; lanes &= lanes - 1) {
      const auto lane = static_cast<std::uint32_t>(__builtin_ctz(lanes));
      counter.found();
      const std::uint32_t triangle = tree.triangle_indices[first + lane];
      if (!(ts[lane] <= t_max) || !replacesNearest(found, ts[lane], t_max, triangle, nearest.triangle)) continue;
      nearest = MollerTrumboreTest::hitFrom(ts[lane], us[lane], vs[lane]);
      nearest.triangle = triangle;
      t_max = ts[lane];
      found = true;
    }
  }
  return false;
}

}  // namespace kdtrace
