#pragma once
// The four ray/triangle intersection tests the engine offers. Each is a
// type with the same two members, so that traversals take the test as a
// template parameter (no call through a pointer per test):
//   Prepared prepare(const Ray&)   work done once per ray
//   bool intersect(const Prepared&, a, b, c, t_max, Hit&)
// intersect returns true, with t, u (weight of a) and v (weight of b),
// when the ray meets the triangle at 0 <= t <= t_max.

#include "geometry/course_tests.h"
#include "geometry/moller_trumbore_test.h"
#include "geometry/watertight_test.h"

#include <string_view>

namespace kdtrace {

enum class TriangleTestKind { plain, optimized, watertight, moller_trumbore };

constexpr std::string_view name(TriangleTestKind kind) {
  return kind == TriangleTestKind::plain       ? "plain"
         : kind == TriangleTestKind::optimized  ? "optimized"
         : kind == TriangleTestKind::watertight ? "watertight"
                                                : "moller-trumbore";
}

// Calls f with the test type of the kind, as f(PlainTest{}) and so on.
template <typename F>
decltype(auto) withTriangleTest(TriangleTestKind kind, F&& f) {
  switch (kind) {
    case TriangleTestKind::plain: return f(PlainTest{});
    case TriangleTestKind::optimized: return f(OptimizedTest{});
    case TriangleTestKind::watertight: return f(WatertightTest{});
    default: return f(MollerTrumboreTest{});
  }
}

}  // namespace kdtrace
