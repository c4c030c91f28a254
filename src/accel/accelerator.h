#pragma once
// The accelerators the engine can trace through, chosen at run time once
// per render: every ray then goes straight to the chosen one's code.

#include "accel/brute_force.h"
#include "accel/kd/kd_accelerator.h"
#include "accel/kd/kd_builder.h"

#include <string>
#include <variant>

namespace kdtrace {

using Accelerator = std::variant<BruteForce, KdAccelerator>;

struct AcceleratorChoice {
  std::string name = "fast";  // brute, classic, fast or kd
  KdTreeOptions kd = fastOptions();

  bool isBruteForce() const { return name == "brute"; }
};

inline Accelerator makeAccelerator(const TriangleSoup& soup, const AcceleratorChoice& choice) {
  if (choice.isBruteForce()) return BruteForce(soup);
  return KdAccelerator(soup, buildKdTree(soup, choice.kd));
}

}  // namespace kdtrace
