#pragma once
// The engine's accelerators as the benchmark's single-ray queries: one
// thread's context around a shared, read-only accelerator.

#include "accel/accelerator.h"
#include "geometry/triangle_tests.h"

#include <limits>

namespace kdtrace {

template <typename Structure, typename Test = OptimizedTest>
class EngineQueries {
public:
  explicit EngineQueries(const Structure& structure)
      : structure_(&structure), context_(structure.template makeContext<false>()) {}

  bool nearest(const Ray& ray, Hit& hit) {
    return structure_->template nearestHit<Test>(ray, std::numeric_limits<float>::infinity(), hit, context_);
  }

  bool occluded(const Ray& ray, float t_max) { return structure_->template occluded<Test>(ray, t_max, context_); }

private:
  const Structure* structure_;
  QueryContext<false> context_;
};

}  // namespace kdtrace
