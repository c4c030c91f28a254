#pragma once
// The two children of an inner node in the order a ray crosses them, for
// the ordered traversals (single rays and packets).

#include <cstdint>

namespace kdtrace {

struct ChildOrder {
  std::uint32_t first, second;
};

// Below first for a direction with a clear sign bit along the split's axis,
// above first otherwise. The choice is a branch, on purpose. Written as a
// choice of values, GCC makes it two conditional moves, and these make the
// next node's address wait for the load of the direction's sign by the
// node's axis: a chain of two loads a step. As a branch, which the
// predictor gets right for a ray's whole walk (its signs do not change),
// the next node is fetched as soon as its index is known. On the AMD EPYC
// (Zen 3) single rays took 0.92 to 0.96 of the time and packets of eight
// 0.93 to 0.97 (the bench in turns with and without; the performance log,
// 2026-12-24). The empty asm hides the two values from the optimiser, so
// that it cannot merge the branch's two sides into conditional moves.
[[gnu::always_inline]] inline ChildOrder childOrder(bool below_first, std::uint32_t below, std::uint32_t above) {
  ChildOrder order{below, above};
  if (!below_first) {
    order = {above, below};
    asm("" : "+r"(order.first), "+r"(order.second));
  }
  return order;
}

}  // namespace kdtrace
