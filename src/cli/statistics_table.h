#pragma once
// The statistics of a render: as an aligned table for people and as JSON
// for scripts, with the same figures under the same names.

#include "accel/accelerator.h"
#include "render/renderer.h"

#include <nlohmann/json.hpp>

#include <ostream>
#include <string>

namespace kdtrace {

struct RenderReport {
  std::string scene;
  std::size_t triangles = 0;
  int width = 0, height = 0;
  std::string camera;
  std::string test;
  AcceleratorChoice accelerator;
  const KdTree* tree = nullptr;  // null for brute force
  double build_seconds = 0;
  int repeats = 1;
  int threads = 1;
  RenderStatistics statistics;  // trace_seconds: the median of the repeats
};

// The accelerator's whole configuration, as JSON.
nlohmann::ordered_json configuration(const AcceleratorChoice& choice);

nlohmann::ordered_json toJson(const RenderReport& report);

// The table: one figure a line, integers with thousands separators.
void printTable(const RenderReport& report, std::ostream& out);

}  // namespace kdtrace
