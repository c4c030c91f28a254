// The assignment's build: each node's box is split in the middle of its
// longest axis, recursively, until fewer than leaf_size triangles remain.

#include "accel/kd/kd_build_support.h"
#include "accel/kd/kd_builder.h"

namespace kdtrace {
namespace {

class MiddleSplitBuilder {
public:
  MiddleSplitBuilder(const TriangleSoup& soup, const KdTreeOptions& options)
      : soup_(soup), options_(options), writer_(options),
        depth_limit_(depthLimit(options, soup.size())) {}

  KdTree build() {
    Bounds3 scene_box;
    std::vector<KdReference> references = initialReferences(soup_, scene_box);
    buildNode(references, scene_box, 0, ReferenceShare::whole(soup_.size()));
    return writer_.finish();
  }

private:
  struct Partition {
    std::vector<KdReference> below, above, here;
  };

  void buildNode(std::vector<KdReference>& references, const Bounds3& box, unsigned depth, ReferenceShare share) {
    std::uint32_t node = writer_.addNode(box);
    int axis = box.longestAxis();
    float split = (box.lo[axis] + box.hi[axis]) / 2;
    // Once rounding leaves a half as large as the whole, halving makes no
    // progress (a box a few floating-point steps wide, or infinite).
    bool halves_shrink = box.lo[axis] < split && split < box.hi[axis];
    if (references.size() < options_.leaf_size || depth >= depth_limit_ || !halves_shrink) {
      writer_.makeLeaf(node, trianglesOf(references), depth);
      return;
    }
    const auto [below_cell, above_cell] = box.halves(axis, split);
    Partition parts = partition(references, axis, split);
    // Copying every triangle into both children is no progress either.
    const std::size_t below = parts.below.size(), above = parts.above.size();
    if ((below == references.size() && above == references.size()) || !share.fits(below + above)) {
      writer_.makeLeaf(node, trianglesOf(references), depth);
      return;
    }
    std::vector<KdReference>().swap(references);  // the parent's list is no longer needed
    writer_.setInnerTriangles(node, trianglesOf(parts.here));
    bool tight = options_.bounds == ChildBounds::tight;
    buildNode(parts.below, tight ? tightBox(parts.below, below_cell) : below_cell, depth + 1,
              share.part(below, below + above));
    std::uint32_t above_node = writer_.nodeCount();
    buildNode(parts.above, tight ? tightBox(parts.above, above_cell) : above_cell, depth + 1,
              share.part(above, below + above));
    writer_.makeInner(node, axis, split, above_node);
  }

  // With straddle=node, a triangle with a vertex in both closed halves
  // stays here (the assignment's rule: within the node's box, a vertex
  // lies in the lower half when its coordinate is <= split). Otherwise a
  // triangle goes to the side its box reaches into, to both when it
  // crosses the plane, and a triangle lying in the plane goes below.
  Partition partition(const std::vector<KdReference>& references, int axis, float split) const {
    Partition parts;
    for (const KdReference& r : references) {
      float lo = r.bounds.lo[axis], hi = r.bounds.hi[axis];
      if (options_.straddle == StraddlePolicy::node) {
        bool in_below = lo <= split, in_above = hi >= split;
        (in_below && in_above ? parts.here : in_below ? parts.below : parts.above).push_back(r);
        continue;
      }
      bool in_below = lo < split || (lo == split && hi == split);
      bool in_above = hi > split;
      if (in_below && in_above) {
        const PartBounds bounds = boundsInChildren(soup_, r.triangle, r.bounds, axis, split, options_.straddle);
        if (!bounds.below.isEmpty()) parts.below.push_back({r.triangle, bounds.below});
        if (!bounds.above.isEmpty()) parts.above.push_back({r.triangle, bounds.above});
      } else {
        (in_below ? parts.below : parts.above).push_back(r);
      }
    }
    return parts;
  }

  const TriangleSoup& soup_;
  const KdTreeOptions& options_;
  KdTreeWriter writer_;
  unsigned depth_limit_;
};

}  // namespace

KdTree buildMiddleSplitTree(const TriangleSoup& soup, const KdTreeOptions& options) {
  return MiddleSplitBuilder(soup, options).build();
}

}  // namespace kdtrace
