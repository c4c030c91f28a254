#pragma once
// What one thread's queries carry from ray to ray: its counters and, for
// trees that store a triangle in several leaves, its mailbox.

#include "accel/mailbox.h"
#include "accel/trace_counters.h"

#include <cstdint>
#include <vector>

namespace kdtrace {

// A node waiting on a traversal's stack, with the ray's interval in it.
struct TraversalEntry {
  std::uint32_t node;
  float t_enter, t_exit;
};

template <bool Counting>
struct QueryContext {
  Counter<Counting> counter;
  Mailbox mailbox;
  std::vector<TraversalEntry> stack;  // sized once, for the deepest path

  explicit QueryContext(std::size_t mailbox_triangles = 0, std::size_t stack_depth = 0)
      : mailbox(mailbox_triangles), stack(stack_depth) {}
};

}  // namespace kdtrace
