#pragma once
// The reference accelerator: every ray tests every triangle, in order.
// Every other accelerator must give exactly its answers.

#include "accel/query_context.h"
#include "accel/triangle_soup.h"

namespace kdtrace {

class BruteForce {
public:
  explicit BruteForce(const TriangleSoup& soup) : soup_(soup) {}

  template <bool Counting>
  QueryContext<Counting> makeContext() const {
    return QueryContext<Counting>();
  }

  // The nearest hit with t <= t_max; at equal t the later triangle wins, as
  // in the course's loop with the optimised test.
  template <typename Test, bool Counting>
  bool nearestHit(const Ray& ray, float t_max, Hit& nearest, QueryContext<Counting>& context) const {
    const typename Test::Prepared prepared = Test::prepare(ray);
    bool found = false;
    for (std::uint32_t i = 0; i < soup_.size(); ++i) {
      context.counter.test();
      const auto& c = soup_.corners[i];
      if (Test::intersect(prepared, c[0], c[1], c[2], t_max, nearest)) {
        context.counter.found();
        nearest.triangle = i;
        t_max = nearest.t;
        found = true;
      }
    }
    return found;
  }

  // Whether any triangle meets the ray at 0 <= t <= t_max; stops at the first.
  template <typename Test, bool Counting>
  bool occluded(const Ray& ray, float t_max, QueryContext<Counting>& context) const {
    const typename Test::Prepared prepared = Test::prepare(ray);
    Hit hit;
    for (std::uint32_t i = 0; i < soup_.size(); ++i) {
      context.counter.test();
      const auto& c = soup_.corners[i];
      if (Test::intersect(prepared, c[0], c[1], c[2], t_max, hit)) {
        context.counter.found();
        return true;
      }
    }
    return false;
  }

private:
  const TriangleSoup& soup_;
};

}  // namespace kdtrace
