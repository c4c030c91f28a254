#pragma once
// Builds a k-d tree variant over a triangle soup.

#include "accel/kd/kd_tree.h"
#include "accel/triangle_soup.h"

namespace kdtrace {

// Dispatches on options.split and records the build time.
KdTree buildKdTree(const TriangleSoup& soup, const KdTreeOptions& options);

// The assignment's split: the middle of the node box's longest axis.
KdTree buildMiddleSplitTree(const TriangleSoup& soup, const KdTreeOptions& options);

// The surface area heuristic over events sorted once (Wald and Havran 2006).
KdTree buildSahTree(const TriangleSoup& soup, const KdTreeOptions& options);

}  // namespace kdtrace
