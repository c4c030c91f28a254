#include "accel/kd/kd_options.h"

#include <algorithm>
#include <thread>

namespace kdtrace {

KdTreeOptions classicOptions() { return KdTreeOptions{}; }

KdTreeOptions fastOptions() {
  KdTreeOptions options;
  options.split = SplitMethod::sah;
  options.straddle = StraddlePolicy::clip;
  options.bounds = ChildBounds::cell;
  options.traversal = Traversal::ordered;
  options.leaf_size = 1;
  // Tests cost far more than steps: on the course scene this halves the
  // tests of the default 1.5 (139,000 to 93,000) at the same trace time.
  options.intersection_cost = 20;
  // Leaves hugging the surface: on the course scene the tests fall from
  // 5.1 to 2.8 per hit or occluded shadow ray, for 23 % more traversal
  // steps and five times the nodes.
  options.termination_factor = 1.3f;
  options.extra_depth = 4;
  return options;
}

unsigned KdTreeOptions::buildThreadCount() const {
  return build_threads > 0 ? build_threads : std::max(1u, std::thread::hardware_concurrency());
}

std::string toString(SplitMethod m) { return m == SplitMethod::middle ? "middle" : "sah"; }

std::string toString(StraddlePolicy p) {
  return p == StraddlePolicy::node ? "node" : p == StraddlePolicy::both ? "both" : "clip";
}

std::string toString(ChildBounds b) { return b == ChildBounds::cell ? "cell" : "tight"; }

std::string toString(Traversal t) { return t == Traversal::recursive ? "recursive" : "ordered"; }

}  // namespace kdtrace
