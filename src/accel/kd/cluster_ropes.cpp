// The ropes of the single rays' upper tree (cluster_ropes.h), written top
// down: a child's faces are its parent's, except the one on the split
// plane, whose rope is its sibling. Each rope is then moved down to the
// smallest node beyond it that still holds the whole face, so that a ray
// crossing the face starts its search there rather than at the sibling.

#include "accel/kd/kd_build_support.h"

namespace kdtrace {
namespace {

class RopeWriter {
public:
  explicit RopeWriter(KdTree& tree) : tree_(tree) { tree.cluster_ropes.resize(tree.cluster_nodes.size()); }

  void write(std::uint32_t node, const Bounds3& cell, const NodeRopes& parent) {
    NodeRopes& ropes = tree_.cluster_ropes[node];
    ropes.cell = cell;
    for (int axis = 0; axis < 3; ++axis)
      for (int side = 0; side < 2; ++side)
        ropes.beyond[axis][side] = tighten(parent.beyond[axis][side], cell, axis, side);
    const KdNode& n = tree_.cluster_nodes[node];
    if (n.isLeaf()) return;
    const int axis = n.axis();
    const auto [below, above] = cell.halves(axis, n.split);
    NodeRopes below_ropes = ropes, above_ropes = ropes;
    below_ropes.beyond[axis][1] = n.aboveChild();
    above_ropes.beyond[axis][0] = node + 1;
    write(node + 1, below, below_ropes);
    write(n.aboveChild(), above, above_ropes);
  }

private:
  // The smallest node in rope's subtree whose cell holds the face (axis,
  // side) of cell: down to the child next to the face where the split is
  // parallel to it, to the child holding it where the face lies on one
  // side of the split, and no further where the split cuts or touches it
  // or lies in the face's own plane (where a child of no width, or the
  // child across an edge of the face, may hold triangles lying in the
  // plane: the traversal from the node visits both sides of such a plane).
  std::uint32_t tighten(std::uint32_t rope, const Bounds3& cell, int axis, int side) const {
    if (rope == NodeRopes::kNone) return rope;
    const float face = side == 1 ? cell.hi[axis] : cell.lo[axis];
    while (!tree_.cluster_nodes[rope].isLeaf()) {
      const KdNode& n = tree_.cluster_nodes[rope];
      const int split_axis = n.axis();
      const std::uint32_t below = rope + 1, above = n.aboveChild();
      if (split_axis == axis && n.split == face)
        break;
      else if (split_axis == axis)
        rope = n.split > face ? below : above;
      else if (cell.hi[split_axis] < n.split)
        rope = below;
      else if (cell.lo[split_axis] > n.split)
        rope = above;
      else
        break;
    }
    return rope;
  }

  KdTree& tree_;
};

}  // namespace

void addClusterRopes(KdTree& tree) {
  if (!tree.options.cluster_ropes || tree.cluster_nodes.empty()) return;
  NodeRopes scene_faces;
  for (auto& faces : scene_faces.beyond) faces[0] = faces[1] = NodeRopes::kNone;
  RopeWriter(tree).write(0, tree.boxes[0], scene_faces);
}

}  // namespace kdtrace
