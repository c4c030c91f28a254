#pragma once
// Exact work counters of a trace. Each thread keeps its own; they are
// summed at the end.

#include <cstdint>

namespace kdtrace {

struct TraceCounters {
  std::uint64_t intersection_tests = 0;
  std::uint64_t intersections_found = 0;

  TraceCounters& operator+=(const TraceCounters& o) {
    intersection_tests += o.intersection_tests;
    intersections_found += o.intersections_found;
    return *this;
  }
};

}  // namespace kdtrace
