#include "accel/kd/kd_options.h"

#include <algorithm>
#include <thread>

namespace kdtrace {

KdTreeOptions classicOptions() { return KdTreeOptions{}; }

KdTreeOptions fastOptions() {
  KdTreeOptions options;
  options.split = SplitMethod::sah;
  options.straddle = StraddlePolicy::clip;
  options.bounds = ChildBounds::cell;
  options.traversal = Traversal::ordered;
  options.leaf_size = 1;
  // Tests cost far more than steps: on the course scene this halves the
  // tests of the default 1.5 (139,000 to 93,000) at the same trace time.
  options.intersection_cost = 20;
  // Leaves hugging the surface: on the course scene the tests fall from
  // 5.1 to 2.8 per hit or occluded shadow ray, for 23 % more traversal
  // steps and five times the nodes.
  options.termination_factor = 1.3f;
  options.extra_depth = 4;
  return options;
}

// Fast's deeper tree costs some 15 to 30 % more trace time; blocks of four
// save another 20 %, of eight 10 % more; with a block costed at one step
// rather than fast's 20 the trees are half the size and trace 10 to 15 %
// faster on the large scenes, and are built sooner. (An empty bonus of 0.4
// or more leaves the dragon's tree too shallow.) Binning the nodes of 1024
// triangles or more builds a quarter sooner on the large scenes at the same
// traversal work (steps and tests per ray within 1 %).
//
// On large scenes a block's test is costed at half a step: the leaves are
// fuller and the tree has half the nodes. A step there waits on a node the
// caches (and the TLB) seldom hold, where a leaf's blocks are read
// together; on the course's teapot, whose tree fits the caches, half a step
// traced 8 % slower, on the 100k teapot single rays 2 % faster and packets
// 2 to 5 % slower, on the 208k teapot single rays 4 % faster and packets as
// fast, on the 409k teapot, the dragon and the 1.6 M teapot 1 to 9 % faster
// (and the trees were built a quarter sooner). That was on an Intel Xeon,
// from 2^18 triangles. On the AMD EPYC, with leaf clusters, ropes and
// slabs, half a step against one: the 200k teapot 1.04 (single rays and
// packets), the 409k teapot 1.02 / 1.05 / 1.01 (single, packets of four,
// of eight), a 639k one 1.01 / 1.03 / 0.99, the dragon (871k) 1.00 / 1.02
// / 0.99, the 1.6 M teapot 0.97 / 0.98 / 0.98 (2026-12-23): half a step
// from 2^19 (since stop 30).
//
// On small scenes, the other way, a block's test is costed at two steps:
// a tree a quarter larger (the course's teapot: 738 KB against 581) with a
// third fewer tests and an eighth more steps, which the caches still hold.
// With leaf clusters, ropes and slabs, single rays took 0.96 to 0.98 of the
// time, packets 0.95 to 0.96 on the course's teapot; 0.97 to 1.00 and 0.96
// to 0.98 on teapots of 4,032 and 12,432 triangles; nothing measurable on
// one of 25,440 or on the 100k teapot (costs of 1.5 and 3 did about as
// well as 2).
//
// Leaf clusters of up to 32 leaves: single rays 0.78 to 0.84 of the time
// on the large bench scenes, 0.98 on the course's teapot (16: 0.81 to
// 0.86; 64 no better); packets walk the subtrees as before, except on the
// largest scenes, where searching the clusters ray by ray took packets of
// four and eight 0.91 / 0.94 of the time on the 1.6 M teapot, 0.94 / 0.98
// on a 1.08 M one, 0.95 / 0.99 on the dragon (871k), 0.95 / 0.99 on a
// 774k teapot, but 0.99 / 1.05 on a 409k teapot (an Intel Xeon). On an AMD
// EPYC (Zen 3), the kind of machine the benchmark's targets are for,
// packets of four gain from fewer triangles on: 0.95 on a 200k teapot
// (automatic camera), 0.95 to 0.96 on the 100k teapot with the course's
// camera (1.00 with the automatic one), but 1.05 on a 50k teapot and 1.11
// on a 25k one; packets of eight 1.00 on the 100k teapot. Of the 100k
// teapot's packets of four, the shadow packets gain, the primary ones
// lose: with the primary packets walking the clusters' subtrees below
// 2^18 triangles, its packets of four took 0.988 of the time (200k and
// 409k teapots: no difference measured).
KdTreeOptions quickestOptions(std::size_t triangles) {
  KdTreeOptions options = fastOptions();
  options.termination_factor = 1;
  options.extra_depth = 0;
  options.empty_bonus = 0.3f;
  options.leaf_block_width = 8;
  options.intersection_cost = triangles >= kQuickestLargeScene   ? 0.5f
                              : triangles >= kQuickestSmallScene ? 1.0f
                                                                 : 2.0f;
  // Shadow rays' origins weighted half as much as the rays from outside:
  // against the plain SAH, single rays 0.95 to 0.98 of the time on the
  // bench's scenes and packets 0.96 to 1.00 in the first sweep, single
  // rays 0.98 to 0.99 and packets 0.99 to 1.00 when checked again (an AMD
  // EPYC, Zen 3; weights of 0.25 to 2 measured, 2 as good on the course's
  // teapot alone, 5 to 18 % slower on the large scenes), with a tenth
  // fewer tests and a tree that builds in 0.87 of the time.
  options.origin_weight = 0.5f;
  options.binned_above = 1024;
  options.leaf_cluster_size = 32;
  // Groups of up to 16 clusters: single rays 0.91 to 0.92 of the time on
  // the 1.6 M teapot, 0.93 to 0.95 on the dragon, 0.94 to 0.98 on the 100k
  // teapot and 0.93 to 0.99 on the course's (an AMD EPYC, Zen 3; groups of
  // 8 gained less, of 24 and 32 as much).
  options.cluster_group_size = 16;
  options.packet_cluster_width = triangles >= kQuickestClusterPackets8          ? 8
                                 : triangles >= kQuickestClusterNearestPackets4 ? 4
                                                                                : 0;
  options.occlusion_packet_cluster_width = triangles >= kQuickestClusterPackets8            ? 8
                                           : triangles >= kQuickestClusterOcclusionPackets4 ? 4
                                                                                            : 0;
  // Ropes: single rays 0.96 to 0.98 of the time on the course's teapot,
  // 0.98 on the 100k teapot and the dragon, 1.00 on the 1.6 M teapot when
  // they came; measured again at stop 30 (the bench's tree without them
  // against with), 0.94 on the course and 100k teapots, 0.96 on the 1.6 M
  // teapot, 0.95 on the dragon.
  options.cluster_ropes = true;
  options.diagonal_slabs = true;
  return options;
}

unsigned KdTreeOptions::buildThreadCount() const {
  return build_threads > 0 ? build_threads : std::max(1u, std::thread::hardware_concurrency());
}

std::string toString(SplitMethod m) { return m == SplitMethod::middle ? "middle" : "sah"; }

std::string toString(StraddlePolicy p) {
  return p == StraddlePolicy::node ? "node" : p == StraddlePolicy::both ? "both" : "clip";
}

std::string toString(ChildBounds b) { return b == ChildBounds::cell ? "cell" : "tight"; }

std::string toString(Traversal t) { return t == Traversal::recursive ? "recursive" : "ordered"; }

}  // namespace kdtrace
