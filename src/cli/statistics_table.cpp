#include "cli/statistics_table.h"

#include <algorithm>
#include <cstdio>

namespace kdtrace {
namespace {

std::string withSeparators(std::uint64_t value) {
  std::string digits = std::to_string(value);
  for (int i = static_cast<int>(digits.size()) - 3; i > 0; i -= 3) digits.insert(i, ",");
  return digits;
}

std::string perRay(std::uint64_t count, std::uint64_t rays) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", rays ? static_cast<double>(count) / rays : 0.0);
  return text;
}

}  // namespace

void StatisticsTable::add(const std::string& name, std::uint64_t value) {
  add(name, withSeparators(value));
}

void StatisticsTable::print(std::ostream& out) const {
  std::size_t width = 0;
  for (const auto& row : rows_) width = std::max(width, row.first.size());
  for (const auto& row : rows_)
    out << row.first << std::string(width + 2 - row.first.size(), ' ') << row.second << "\n";
}

void addRenderStatistics(StatisticsTable& table, const RenderStatistics& statistics) {
  std::uint64_t rays = statistics.primary_rays + statistics.shadow_rays;
  table.add("primary rays", statistics.primary_rays);
  table.add("shadow rays", statistics.shadow_rays);
  table.add("hits", statistics.hits);
  table.add("occluded", statistics.occluded);
  table.add("intersection tests", statistics.counters.intersection_tests);
  table.add("  per ray", perRay(statistics.counters.intersection_tests, rays));
  table.add("intersections found", statistics.counters.intersections_found);
  char seconds[32];
  std::snprintf(seconds, sizeof seconds, "%.3f s", statistics.trace_seconds);
  table.add("trace time", seconds);
}

}  // namespace kdtrace
