#pragma once
// A run of triangle references in a k-d tree: a leaf's, or an inner node's
// own list.

#include <cstdint>

namespace kdtrace {

// triangle_indices[first, first + count) of the tree.
struct TriangleRun {
  std::uint32_t first = 0;
  std::uint32_t count = 0;
};

}  // namespace kdtrace
