#include "accel/kd/kd_builder.h"

#include "accel/kd/kd_build_support.h"

#include <chrono>
#include <stdexcept>
#include <string>

namespace kdtrace {

KdTree buildKdTree(const TriangleSoup& soup, const KdTreeOptions& options) {
  if (options.leaf_block_width != 0 && options.leaf_block_width != 4 && options.leaf_block_width != 8)
    throw std::invalid_argument("leaf blocks hold 4 or 8 triangles, not " + std::to_string(options.leaf_block_width));
  auto start = std::chrono::steady_clock::now();
  KdTree tree = options.split == SplitMethod::middle ? buildMiddleSplitTree(soup, options)
                                                     : buildSahTree(soup, options);
  addLeafBlocks(tree, soup);
  tree.build_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return tree;
}

}  // namespace kdtrace
