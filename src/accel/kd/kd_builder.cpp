#include "accel/kd/kd_builder.h"

#include "accel/kd/kd_build_support.h"

#include <chrono>

namespace kdtrace {

KdTree buildKdTree(const TriangleSoup& soup, const KdTreeOptions& options) {
  auto start = std::chrono::steady_clock::now();
  KdTree tree = options.split == SplitMethod::middle ? buildMiddleSplitTree(soup, options)
                                                     : buildSahTree(soup, options);
  addLeafBlocks(tree, soup);
  tree.build_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return tree;
}

}  // namespace kdtrace
