#include "cli/statistics_table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace kdtrace {
namespace {

// A float option as the user wrote it (0.2, not 0.20000000298023224).
double decimal(float value) { return std::round(double(value) * 1e6) / 1e6; }

std::string grouped(std::uint64_t value) {
  std::string digits = std::to_string(value);
  for (int i = static_cast<int>(digits.size()) - 3; i > 0; i -= 3) digits.insert(i, ",");
  return digits;
}

std::string fixed(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

}  // namespace

nlohmann::ordered_json configuration(const AcceleratorChoice& choice) {
  nlohmann::ordered_json c;
  c["name"] = choice.name;
  if (choice.isBruteForce()) return c;
  const KdTreeOptions& kd = choice.kd;
  c["split"] = toString(kd.split);
  c["straddle"] = toString(kd.straddle);
  c["bounds"] = toString(kd.bounds);
  c["traversal"] = toString(kd.traversal);
  c["leaf_size"] = kd.leaf_size;
  c["max_depth"] = kd.max_depth;
  c["extra_depth"] = kd.extra_depth;
  c["traversal_cost"] = decimal(kd.traversal_cost);
  c["intersection_cost"] = decimal(kd.intersection_cost);
  c["empty_bonus"] = decimal(kd.empty_bonus);
  c["termination_factor"] = decimal(kd.termination_factor);
  c["origin_weight"] = decimal(kd.origin_weight);
  c["leaf_block_width"] = kd.leaf_block_width;
  c["binned_above"] = kd.binned_above;
  c["leaf_cluster_size"] = kd.leaf_cluster_size;
  c["cluster_group_size"] = kd.cluster_group_size;
  c["packet_cluster_width"] = kd.packet_cluster_width;
  c["occlusion_packet_cluster_width"] = kd.occlusion_packet_cluster_width;
  c["cluster_ropes"] = kd.cluster_ropes;
  c["diagonal_slabs"] = kd.diagonal_slabs;
  c["build_threads"] = kd.build_threads;
  return c;
}

nlohmann::ordered_json toJson(const RenderReport& r) {
  const RenderStatistics& s = r.statistics;
  const TraceCounts total = s.total();
  nlohmann::ordered_json j;
  j["scene"] = r.scene;
  j["triangles"] = r.triangles;
  j["width"] = r.width;
  j["height"] = r.height;
  j["camera"] = r.camera;
  j["intersection_test"] = r.test;
  j["accelerator"] = configuration(r.accelerator);
  j["primary_rays"] = s.primary_rays;
  j["shadow_rays"] = s.shadow_rays;
  j["hits"] = s.hits;
  j["occluded"] = s.occluded;
  j["intersection_tests"] = total.intersection_tests;
  j["intersections_found"] = total.intersections_found;
  j["traversal_steps"] = total.traversal_steps;
  j["leaves_visited"] = total.leaves_visited;
  j["cluster_box_blocks"] = total.cluster_box_blocks;
  j["primary_intersection_tests"] = s.primary.intersection_tests;
  j["primary_intersections_found"] = s.primary.intersections_found;
  j["primary_traversal_steps"] = s.primary.traversal_steps;
  j["build_seconds"] = r.build_seconds;
  j["trace_seconds"] = s.trace_seconds;
  j["repeats"] = r.repeats;
  j["threads"] = r.threads;
  j["nodes"] = r.tree ? r.tree->nodes.size() : 0;
  j["leaves"] = r.tree ? r.tree->leaves : 0;
  j["max_depth"] = r.tree ? r.tree->max_depth : 0;
  j["tree_references"] = r.tree ? r.tree->references : 0;
  j["tree_bytes"] = r.tree ? r.tree->bytes() : 0;
  j["leaf_clusters"] = r.tree ? r.tree->leaf_clusters : 0;
  j["cluster_nodes"] = r.tree ? r.tree->cluster_nodes.size() : 0;
  j["cluster_groups"] = r.tree ? r.tree->clusterGroupCount() : 0;
  return j;
}

void printTable(const RenderReport& r, std::ostream& out) {
  const RenderStatistics& s = r.statistics;
  const TraceCounts total = s.total();
  const double rays = std::max<double>(1, double(s.primary_rays + s.shadow_rays));
  std::vector<std::pair<std::string, std::string>> rows = {
      {"scene", r.scene},
      {"triangles", grouped(r.triangles)},
      {"image", std::to_string(r.width) + " x " + std::to_string(r.height) + ", " + r.camera + " camera"},
      {"intersection test", r.test},
      {"accelerator", configuration(r.accelerator).dump()},
  };
  if (r.tree) {
    rows.push_back({"tree", grouped(r.tree->nodes.size()) + " nodes, " + grouped(r.tree->leaves) + " leaves, depth " +
                                std::to_string(r.tree->max_depth) + ", " + grouped(r.tree->references) +
                                " references, " + grouped(r.tree->bytes()) + " bytes"});
    if (r.tree->leaf_clusters > 0)
      rows.push_back({"leaf clusters", grouped(r.tree->leaf_clusters) + " (" +
                                           (r.tree->cluster_groups.empty()
                                                ? ""
                                                : grouped(r.tree->clusterGroupCount()) + " groups of them; ") +
                                           "single rays search " + grouped(r.tree->cluster_nodes.size()) + " nodes" +
                                           (r.tree->cluster_ropes.empty() ? ")" : ", with ropes)")});
    rows.push_back({"build time", fixed(r.build_seconds * 1000, 1) + " ms"});
  }
  rows.insert(rows.end(), {
      {"primary rays", grouped(s.primary_rays)},
      {"shadow rays", grouped(s.shadow_rays)},
      {"hits", grouped(s.hits)},
      {"occluded", grouped(s.occluded)},
      {"intersection tests", grouped(total.intersection_tests) + "  (" + fixed(total.intersection_tests / rays, 2) +
                                 " per ray; primary " + grouped(s.primary.intersection_tests) + ")"},
      {"intersections found", grouped(total.intersections_found)},
      {"traversal steps", grouped(total.traversal_steps) + "  (" + fixed(total.traversal_steps / rays, 2) + " per ray)"},
      {"leaves visited", grouped(total.leaves_visited)},
  });
  if (total.cluster_box_blocks > 0)
    rows.push_back({"cluster box blocks", grouped(total.cluster_box_blocks) +
                                              "  (of the steps: blocks of eight leaf or cluster boxes tested)"});
  rows.insert(rows.end(), {
      {"trace time", fixed(s.trace_seconds * 1000, 1) + " ms, " + std::to_string(r.threads) +
                         (r.threads > 1 ? " threads" : " thread") +
                         (r.repeats > 1 ? "  (median of " + std::to_string(r.repeats) + ")" : "")},
  });
  std::size_t width = 0;
  for (const auto& row : rows) width = std::max(width, row.first.size());
  for (const auto& row : rows) out << row.first << std::string(width + 2 - row.first.size(), ' ') << row.second << "\n";
}

}  // namespace kdtrace
