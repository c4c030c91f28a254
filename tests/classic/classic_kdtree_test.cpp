// The assignment's k-d tree: its structure, and that its search finds exactly
// the nearest hit brute force finds, on the teapot and on degenerate scenes.

#include "classic_scene.h"
#include "scene/teapot.h"

#include <gtest/gtest.h>

#include <map>

namespace classic_test {
namespace {

struct TreeShape {
  std::map<const Triangle<FLOAT>*, int> stored;  // how often each triangle is stored
  unsigned depth = 0;
  unsigned nodes = 0;
};

bool vertexInside(const BoundingBox& box, const Triangle<FLOAT>* t) {
  return box.contains(t->p0) && box.contains(t->p1) && box.contains(t->p2);
}

void walk(const KDTree* node, unsigned depth, bool is_root, TreeShape& shape) {
  ++shape.nodes;
  shape.depth = std::max(shape.depth, depth);
  for (const Triangle<FLOAT>* t : node->triangles) {
    ++shape.stored[t];
    if (!is_root) {
      EXPECT_TRUE(vertexInside(node->box, t)) << "a triangle sticks out of its child's box";
    }
  }
  for (const KDTree* child : {node->left, node->right}) {
    if (child == nullptr) continue;
    for (unsigned axis = 0; axis < 3; ++axis) {
      EXPECT_GE(child->box.min[axis], node->box.min[axis]);
      EXPECT_LE(child->box.max[axis], node->box.max[axis]);
    }
    walk(child, depth + 1, false, shape);
  }
}

TreeShape checkedShape(const KDTree* root, const TriangleSet& set) {
  TreeShape shape;
  walk(root, 0, true, shape);
  EXPECT_EQ(shape.stored.size(), set.pointers.size());
  for (const Triangle<FLOAT>* t : set.pointers) EXPECT_EQ(shape.stored[t], 1);
  return shape;
}

// Counts rays whose nearest hit differs from brute force's. A different
// triangle is accepted only at exactly the same t (a tie, e.g. a shared
// edge), and then counted in ties.
struct Agreement {
  unsigned rays = 0, hits = 0, ties = 0, mismatches = 0;
};

void compare(KDTree* tree, const TriangleSet& set, const Vec& eye, const Vec& direction,
             Agreement& agreement) {
  Triangle<FLOAT>* expected = nullptr;
  Triangle<FLOAT>* actual = nullptr;
  FLOAT expected_t = 0, actual_t = 0, u, v;
  bool expected_hit = bruteForceNearest(set.pointers, eye, direction, expected, expected_t);
  bool actual_hit = tree->hasNearestTriangle(eye, direction, actual, actual_t, u, v);
  ++agreement.rays;
  agreement.hits += expected_hit;
  if (expected_hit != actual_hit || (expected_hit && expected_t != actual_t)) {
    ++agreement.mismatches;
  } else if (expected_hit && expected != actual) {
    ++agreement.ties;
  }
}

TriangleSet teapot() { return fromMesh(kdtrace::makeTeapot()); }

TEST(ClassicKDTree, StoresEveryTeapotTriangleExactlyOnce) {
  TriangleSet set = teapot();
  std::unique_ptr<KDTree> tree(KDTree::buildTree(set.pointers));
  TreeShape shape = checkedShape(tree.get(), set);
  EXPECT_GT(shape.nodes, 100u);
}

TEST(ClassicKDTree, RootBoxIsTheSceneBox) {
  TriangleSet set = teapot();
  std::unique_ptr<KDTree> tree(KDTree::buildTree(set.pointers));
  EXPECT_NEAR(tree->box.min[0], -3, 1e-5);
  EXPECT_NEAR(tree->box.max[0], 3.434, 1e-5);
  EXPECT_NEAR(tree->box.min[1], 0, 1e-5);
  EXPECT_NEAR(tree->box.max[1], 3.15, 1e-5);
  EXPECT_NEAR(tree->box.min[2], -2, 1e-5);
  EXPECT_NEAR(tree->box.max[2], 2, 1e-5);
}

// A node without children holds fewer triangles than the bound, or was split
// and every one of its triangles lies in both halves.
TEST(ClassicKDTree, ChildlessNodesAreLeavesOrHoldOnlyStraddlingTriangles) {
  TriangleSet set = teapot();
  std::unique_ptr<KDTree> tree(KDTree::buildTree(set.pointers));
  std::vector<const KDTree*> stack = {tree.get()};
  unsigned leaves = 0;
  while (!stack.empty()) {
    const KDTree* node = stack.back();
    stack.pop_back();
    for (const KDTree* child : {node->left, node->right})
      if (child) stack.push_back(child);
    if (node->left != nullptr || node->right != nullptr) continue;
    if (node->triangles.size() < KDTree::MAX_TRIANGLES_PER_LEAF) {
      ++leaves;
      continue;
    }
    BoundingBox left, right;
    node->box.split(left, right);
    for (Triangle<FLOAT>* t : node->triangles)
      EXPECT_TRUE(left.contains(t) && right.contains(t));
  }
  EXPECT_GT(leaves, 100u);
}

TEST(ClassicKDTree, EveryPixelRayOfTheTeapotFindsTheBruteForceHit) {
  TriangleSet set = teapot();
  std::unique_ptr<KDTree> tree(KDTree::buildTree(set.pointers));
  // The course camera at 256 x 256, as classic/raytracer.cc traces it.
  const Vec eye(0.05, 1.0, 200), upper_left(-1.55, 2.6, 100);
  Agreement agreement;
  for (int x = 0; x < 256; ++x)
    for (int y = 0; y < 256; ++y)
      compare(tree.get(), set,
              eye, upper_left + Vec(1, 0, 0) * (3.2f / 256 * x) + Vec(0, -1, 0) * (3.2f / 256 * y) - eye,
              agreement);
  EXPECT_EQ(agreement.mismatches, 0u);
  EXPECT_GT(agreement.hits, 17000u);
  EXPECT_LT(agreement.ties, 20u);
}

TEST(ClassicKDTree, HundredThousandRandomRaysFindTheBruteForceHit) {
  TriangleSet set = teapot();
  std::unique_ptr<KDTree> tree(KDTree::buildTree(set.pointers));
  std::mt19937 random(2026);
  Agreement agreement;
  for (int i = 0; i < 100000; ++i) {
    // Half the rays start outside the teapot's box, half inside it.
    Vec origin = i % 2 ? randomPoint(random, Vec(-8, -5, -7), Vec(8, 8, 7))
                       : randomPoint(random, Vec(-3, 0, -2), Vec(3.434, 3.15, 2));
    compare(tree.get(), set, origin, randomDirection(random), agreement);
  }
  EXPECT_EQ(agreement.mismatches, 0u);
  EXPECT_GT(agreement.hits, 20000u);
  EXPECT_LT(agreement.ties, 20u);
}

// Builds the tree for a degenerate scene (which must terminate with bounded
// depth), checks its structure, and compares 20,000 random rays aimed at
// the scene with brute force.
void checkDegenerate(const TriangleSet& set, const Vec& low, const Vec& high) {
  std::unique_ptr<KDTree> tree(KDTree::buildTree(const_cast<TriangleSet&>(set).pointers));
  TreeShape shape = checkedShape(tree.get(), set);
  // Every level halves a box: a float box runs out of halvings within a few
  // hundred levels, whatever the input.
  EXPECT_LT(shape.depth, 800u);
  std::mt19937 random(7);
  Agreement agreement;
  Vec centre = (low + high) * FLOAT(0.5);
  for (int i = 0; i < 20000; ++i) {
    Vec origin = randomPoint(random, low, high) + randomDirection(random) *
                                                      ((high - low).length() + 1);
    Vec target = i % 4 ? randomPoint(random, low, high) : centre;
    compare(tree.get(), set, origin, target - origin, agreement);
  }
  EXPECT_EQ(agreement.mismatches, 0u);
}

TEST(ClassicKDTree, ManyIdenticalTriangles) {
  TriangleSet set;
  for (int i = 0; i < 1000; ++i) set.add(Vec(0, 0, 0), Vec(1, 0, 0), Vec(0, 1, 0.5));
  checkDegenerate(set, Vec(0, 0, 0), Vec(1, 1, 0.5));
}

TEST(ClassicKDTree, AllVerticesEqual) {
  TriangleSet set;
  for (int i = 0; i < 500; ++i) set.add(Vec(1, 2, 3), Vec(1, 2, 3), Vec(1, 2, 3));
  checkDegenerate(set, Vec(1, 2, 3), Vec(1, 2, 3));
}

TEST(ClassicKDTree, ManyPointTrianglesBesideARealOne) {
  // The points' box shrinks towards them until rounding stops the split.
  TriangleSet set;
  set.add(Vec(0, 0, 0), Vec(1, 0, 0), Vec(0, 1, 0));
  for (int i = 0; i < 100; ++i) set.add(Vec(0.3f, 0.3f, 0.3f), Vec(0.3f, 0.3f, 0.3f), Vec(0.3f, 0.3f, 0.3f));
  checkDegenerate(set, Vec(0, 0, 0), Vec(1, 1, 0.3f));
}

TEST(ClassicKDTree, FlatScene) {
  TriangleSet set;
  std::mt19937 random(11);
  for (int i = 0; i < 2000; ++i) {
    Vec a = randomPoint(random, Vec(-10, 0, -10), Vec(10, 0, 10));
    set.add(a, a + randomPoint(random, Vec(-1, 0, -1), Vec(1, 0, 1)),
            a + randomPoint(random, Vec(-1, 0, -1), Vec(1, 0, 1)));
  }
  checkDegenerate(set, Vec(-11, 0, -11), Vec(11, 0, 11));
}

TEST(ClassicKDTree, HugeCoordinates) {
  TriangleSet set;
  std::mt19937 random(13);
  const Vec offset(1e6, -1e6, 1e6);
  for (int i = 0; i < 2000; ++i) {
    Vec a = offset + randomPoint(random, Vec(-100, -100, -100), Vec(100, 100, 100));
    set.add(a, a + randomPoint(random, Vec(-5, -5, -5), Vec(5, 5, 5)),
            a + randomPoint(random, Vec(-5, -5, -5), Vec(5, 5, 5)));
  }
  checkDegenerate(set, offset - Vec(105, 105, 105), offset + Vec(105, 105, 105));
}

TEST(ClassicKDTree, NaNAndInfiniteCoordinatesDoNotBreakTheBuild) {
  TriangleSet set;
  std::mt19937 random(17);
  for (int i = 0; i < 500; ++i) {
    Vec a = randomPoint(random, Vec(-1, -1, -1), Vec(1, 1, 1));
    set.add(a, a + Vec(0.1, 0, 0), a + Vec(0, 0.1, 0));
  }
  for (int i = 0; i < 20; ++i) {
    set.add(Vec(NAN, 0, 0), Vec(0, 0, 0), Vec(0, 1, 0));
    set.add(Vec(INFINITY, 0, 0), Vec(0, 0, 0), Vec(0, 1, 0));
  }
  std::unique_ptr<KDTree> tree(KDTree::buildTree(set.pointers));
  TreeShape shape;
  walk(tree.get(), 0, true, shape);
  for (const Triangle<FLOAT>* t : set.pointers) EXPECT_EQ(shape.stored[t], 1);
  EXPECT_LT(shape.depth, 800u);
}

}  // namespace
}  // namespace classic_test
