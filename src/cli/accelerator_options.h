#pragma once
// The command line's choice of accelerator: --accel brute|classic|fast|quickest|kd
// and the k-d tree's options, which refine the preset.

#include "accel/accelerator.h"

#include <CLI/CLI.hpp>

namespace kdtrace {

// Registers the options on command; choice is filled in by finishChoice.
struct AcceleratorArguments {
  std::string accel = "fast";
  std::string split, straddle, bounds, traversal;
  unsigned leaf_size = 0, max_depth = 0, build_threads = 0;
  int extra_depth = -1;
  float traversal_cost = -1, intersection_cost = -1, empty_bonus = -1, termination_factor = -1, origin_weight = -1;
  int leaf_block_width = -1;           // -1: the preset's
  int binned_above = -1;               // -1: the preset's
  int leaf_cluster_size = -1;          // -1: the preset's
  int cluster_groups = -1;             // -1: the preset's
  int packet_clusters = -1;            // -1: the preset's
  int occlusion_packet_clusters = -1;  // -1: the preset's
  int ropes = -1;                      // -1: the preset's
  int diagonal_slabs = -1;             // -1: the preset's
};

void addAcceleratorOptions(CLI::App& command, AcceleratorArguments& arguments);

// The preset named by --accel, for a scene of this many triangles (which
// quickest's costs depend on), with the explicitly given options applied.
AcceleratorChoice finishChoice(const AcceleratorArguments& arguments, std::size_t triangles = 0);

}  // namespace kdtrace
