#pragma once
// What one thread's queries carry from ray to ray: its counters, for trees
// that store a triangle in several leaves its mailbox, and for trees with
// ropes where its last nearest hit was found.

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
  // With ropes (KdTreeOptions::cluster_ropes): the single rays' node (a
  // cluster or a leaf) where the last nearest hit was found, where the next
  // ray starting in that node's cell (a shadow ray from the hit, as a rule)
  // begins its search. Any node would give the same answers: the search
  // begins there only for a ray whose origin the cell holds.
  std::uint32_t last_hit_node = ~0u;

  explicit QueryContext(std::size_t mailbox_triangles = 0, std::size_t stack_depth = 0)
      : mailbox(mailbox_triangles), stack(stack_depth) {}
};

}  // namespace kdtrace
