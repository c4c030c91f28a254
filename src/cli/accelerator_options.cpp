#include "cli/accelerator_options.h"

#include <type_traits>

namespace kdtrace {

void addAcceleratorOptions(CLI::App& command, AcceleratorArguments& a) {
  command.add_option("--accel", a.accel,
                     "brute (every triangle), classic (the assignment's tree), fast (the fewest tests "
                     "measured, at most 3 per hit), quickest (the quickest trace measured, the bench's tree; "
                     "with --test moller-trumbore, its leaf blocks' test) or kd (the assignment's tree refined by "
                     "the options below)")
      ->check(CLI::IsMember({"brute", "classic", "fast", "quickest", "kd"}))
      ->capture_default_str();
  command.add_option("--split", a.split, "k-d tree split: middle (of the longest axis) or sah")
      ->check(CLI::IsMember({"middle", "sah"}));
  command.add_option("--straddle", a.straddle,
                     "triangles crossing a split: node (kept there), both (both children, "
                     "mailbox) or clip (both children, clipped)")
      ->check(CLI::IsMember({"node", "both", "clip"}));
  command.add_option("--bounds", a.bounds, "child boxes: cell (halves) or tight (shrunk to the triangles)")
      ->check(CLI::IsMember({"cell", "tight"}));
  command.add_option("--traversal", a.traversal, "recursive (children, then own list) or ordered (front to back)")
      ->check(CLI::IsMember({"recursive", "ordered"}));
  command.add_option("--leaf-size", a.leaf_size, "nodes with fewer triangles become leaves (classic: 16)")
      ->check(CLI::Range(1u, 1000000u));
  command.add_option("--max-depth", a.max_depth, "depth limit (default: 8 + 1.3 log2 N; N / w with leaf blocks of w)")
      ->check(CLI::Range(1u, 1000u));
  command.add_option("--extra-depth", a.extra_depth, "levels beyond the automatic depth limit (fast: 4)")
      ->check(CLI::Range(0, 100));
  command.add_option("--build-threads", a.build_threads, "threads building the SAH tree and its leaf blocks (default: all cores)")
      ->check(CLI::Range(1u, 256u));
  command.add_option("--traversal-cost", a.traversal_cost, "SAH cost of a traversal step (default 1)")
      ->check(CLI::PositiveNumber);
  command.add_option("--intersection-cost", a.intersection_cost, "SAH cost of a test (default 1.5)")
      ->check(CLI::PositiveNumber);
  command.add_option("--empty-bonus", a.empty_bonus, "SAH discount for cutting off empty space (default 0.2)")
      ->check(CLI::Range(0.0f, 0.99f));
  command.add_option("--origin-weight", a.origin_weight,
                     "SAH: weight of rays starting on the surface (shadow rays), which start in a child by its share "
                     "of the triangles (default 0; quickest: 0.5)")
      ->check(CLI::Range(0.0f, 100.0f));
  command.add_option("--termination-factor", a.termination_factor,
                     "SAH: a node becomes a leaf when splitting costs this many times the leaf "
                     "(default 1; below 1 fewer splits; fast: 1.3, which lets leaves hug the surface)")
      ->check(CLI::Range(0.5f, 10.0f));
  command.add_option("--leaf-blocks", a.leaf_block_width,
                     "leaves as blocks of 4 or 8 triangles, tested at once (SSE, AVX) with --test moller-trumbore; "
                     "0: none (classic's and fast's; quickest: 8)")
      ->check(CLI::IsMember({0, 4, 8}));
  command.add_option("--binned-above", a.binned_above,
                     "SAH nodes of at least this many triangles split at the boundaries of bins (one for every two triangles, "
                     "at most 1024 per axis), "
                     "not at every event: a quicker build (0: never, classic's and fast's; quickest: 1024)")
      ->check(CLI::Range(0, 1 << 30));
  command.add_option("--leaf-clusters", a.leaf_cluster_size,
                     "subtrees of at most this many leaves with triangles searched by their leaves' boxes (SIMD slab "
                     "tests), not by their splits; ordered traversal of cells only (0: none, classic's and fast's)")
      ->check(CLI::Range(0, 32));
  command.add_option("--cluster-groups", a.cluster_groups,
                     "subtrees above the leaf clusters holding 2 to this many of them searched by the clusters' boxes "
                     "(SIMD slab tests of eight), not by their splits (0: none)")
      ->check(CLI::Range(0, 32));
  command.add_option("--packet-clusters", a.packet_clusters,
                     "nearest-hit packets of at most this many rays (4 or 8) search the leaf clusters ray by ray, "
                     "walking only the tree above them (0: none; quickest: 4 from 2^18 triangles, 8 from 2^20)")
      ->check(CLI::IsMember({0, 4, 8}));
  command.add_option("--occlusion-packet-clusters", a.occlusion_packet_clusters,
                     "the same for any-hit packets, the shadow rays' (0: none; quickest: 4 from 2^16 triangles, 8 "
                     "from 2^20)")
      ->check(CLI::IsMember({0, 4, 8}));
  command.add_option("--ropes", a.ropes,
                     "1: ropes between the cells above the leaf clusters; a single ray starting inside the scene (a "
                     "shadow ray) starts in the cluster of its thread's last nearest hit and walks on from cell to "
                     "cell (0: none; quickest: 1)")
      ->check(CLI::IsMember({0, 1}));
  command.add_option("--diagonal-slabs", a.diagonal_slabs,
                     "1: a ray from outside the scene's box, once in it, is tested against the six slabs of the face "
                     "diagonals around the triangles (an 18-DOP with the box) and searches no further if it misses "
                     "them; ordered traversal only (0: none)")
      ->check(CLI::IsMember({0, 1}));
}

AcceleratorChoice finishChoice(const AcceleratorArguments& a, std::size_t triangles) {
  AcceleratorChoice choice;
  choice.name = a.accel;
  choice.kd = a.accel == "fast"       ? fastOptions()
              : a.accel == "quickest" ? quickestOptions(triangles)
                                      : classicOptions();
  KdTreeOptions& kd = choice.kd;
  if (!a.split.empty()) kd.split = a.split == "sah" ? SplitMethod::sah : SplitMethod::middle;
  if (!a.straddle.empty())
    kd.straddle = a.straddle == "node" ? StraddlePolicy::node
                  : a.straddle == "both" ? StraddlePolicy::both
                                         : StraddlePolicy::clip;
  if (!a.bounds.empty()) kd.bounds = a.bounds == "tight" ? ChildBounds::tight : ChildBounds::cell;
  if (!a.traversal.empty()) kd.traversal = a.traversal == "ordered" ? Traversal::ordered : Traversal::recursive;
  if (a.leaf_size > 0) kd.leaf_size = a.leaf_size;
  if (a.max_depth > 0) kd.max_depth = a.max_depth;
  if (a.extra_depth >= 0) kd.extra_depth = static_cast<unsigned>(a.extra_depth);
  if (a.build_threads > 0) kd.build_threads = a.build_threads;
  if (a.traversal_cost > 0) kd.traversal_cost = a.traversal_cost;
  if (a.intersection_cost > 0) kd.intersection_cost = a.intersection_cost;
  if (a.empty_bonus >= 0) kd.empty_bonus = a.empty_bonus;
  if (a.termination_factor > 0) kd.termination_factor = a.termination_factor;
  if (a.origin_weight >= 0) kd.origin_weight = a.origin_weight;
  if (a.leaf_block_width >= 0) kd.leaf_block_width = static_cast<unsigned>(a.leaf_block_width);
  if (a.binned_above >= 0) kd.binned_above = static_cast<unsigned>(a.binned_above);
  if (a.leaf_cluster_size >= 0) kd.leaf_cluster_size = static_cast<unsigned>(a.leaf_cluster_size);
  // The preset's packet search of clusters and its ropes go with its
  // clusters: without them they are off unless asked for, and the build
  // refuses them then.
  const auto with_clusters = [&](int given, auto& field) {
    using Field = std::remove_reference_t<decltype(field)>;
    if (given >= 0) field = static_cast<Field>(given);
    else if (kd.leaf_cluster_size == 0) field = Field{};
  };
  with_clusters(a.packet_clusters, kd.packet_cluster_width);
  with_clusters(a.occlusion_packet_clusters, kd.occlusion_packet_cluster_width);
  with_clusters(a.ropes, kd.cluster_ropes);
  with_clusters(a.cluster_groups, kd.cluster_group_size);
  if (a.diagonal_slabs >= 0) kd.diagonal_slabs = a.diagonal_slabs == 1;
  return choice;
}

}  // namespace kdtrace
