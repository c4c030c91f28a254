#include "accel/kd/kd_builder.h"

#include "accel/kd/kd_build_support.h"

#include <chrono>
#include <stdexcept>
#include <string>

namespace kdtrace {

namespace {

void checkLeafOptions(const KdTreeOptions& options) {
  if (options.leaf_block_width != 0 && options.leaf_block_width != 4 && options.leaf_block_width != 8)
    throw std::invalid_argument("leaf blocks hold 4 or 8 triangles, not " + std::to_string(options.leaf_block_width));
  if (options.leaf_cluster_size > 32)
    throw std::invalid_argument("leaf clusters hold at most 32 leaves, not " +
                                std::to_string(options.leaf_cluster_size));
  if (options.cluster_group_size > 32)
    throw std::invalid_argument("cluster groups hold at most 32 leaf clusters, not " +
                                std::to_string(options.cluster_group_size));
  if (options.cluster_group_size > 0 && options.leaf_cluster_size == 0)
    throw std::invalid_argument("cluster groups group leaf clusters: a tree with them (leaf clusters of 1 to 32)");
  const bool cells_in_order = options.traversal == Traversal::ordered && options.bounds == ChildBounds::cell &&
                              options.straddle != StraddlePolicy::node;
  if (options.leaf_cluster_size > 0 && !cells_in_order)
    throw std::invalid_argument(
        "leaf clusters need the ordered traversal of cells with straddlers in the children "
        "(traversal=ordered, bounds=cell, straddle=both or clip)");
  for (const unsigned width : {options.packet_cluster_width, options.occlusion_packet_cluster_width}) {
    if (width != 0 && width != 4 && width != 8)
      throw std::invalid_argument("packets of 4 or 8 rays search leaf clusters ray by ray, not of " +
                                  std::to_string(width));
    if (width > 0 && options.leaf_cluster_size == 0)
      throw std::invalid_argument("packets search leaf clusters only in a tree with them (leaf clusters of 1 to 32)");
  }
  if (options.cluster_ropes && options.leaf_cluster_size == 0)
    throw std::invalid_argument(
        "ropes join the cells above the leaf clusters: a tree with them (leaf clusters of 1 to 32)");
  if (options.diagonal_slabs && options.traversal != Traversal::ordered)
    throw std::invalid_argument("the face diagonals' slabs are tested by the ordered traversal (traversal=ordered)");
}

}  // namespace

KdTree buildKdTree(const TriangleSoup& soup, const KdTreeOptions& options) {
  checkLeafOptions(options);
  auto start = std::chrono::steady_clock::now();
  KdTree tree = options.split == SplitMethod::middle ? buildMiddleSplitTree(soup, options)
                                                     : buildSahTree(soup, options);
  addLeafBlocks(tree, soup);
  addLeafClusters(tree, soup);
  addClusterRopes(tree);
  if (options.diagonal_slabs && !tree.boxes.empty())
    tree.diagonal_slabs = DiagonalSlabs(soup.corners, tree.boxes[0]);
  tree.build_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return tree;
}

}  // namespace kdtrace
