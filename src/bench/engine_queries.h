#pragma once
// The engine's accelerators as the benchmark's single-ray queries: one
// thread's context around a shared, read-only accelerator. Counting, the
// context also counts the work (bench --by-kind's steps and tests).

#include "accel/accelerator.h"
#include "geometry/triangle_tests.h"

#include <limits>

namespace kdtrace {

template <typename Structure, typename Test = OptimizedTest, bool Counting = false>
class EngineQueries {
public:
  explicit EngineQueries(const Structure& structure)
      : structure_(&structure), context_(structure.template makeContext<Counting>()) {}

  bool nearest(const Ray& ray, Hit& hit) {
    return structure_->template nearestHit<Test>(ray, std::numeric_limits<float>::infinity(), hit, context_);
  }

  bool occluded(const Ray& ray, float t_max) { return structure_->template occluded<Test>(ray, t_max, context_); }

  const TraceCounts& counts() const { return context_.counter.counts; }

private:
  const Structure* structure_;
  QueryContext<Counting> context_;
};

}  // namespace kdtrace
