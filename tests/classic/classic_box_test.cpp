// The assignment's bounding box: containment, the midpoint split, the slab test.

#include "classic_scene.h"

#include <gtest/gtest.h>

namespace classic_test {
namespace {

BoundingBox box(FLOAT x0, FLOAT y0, FLOAT z0, FLOAT x1, FLOAT y1, FLOAT z1) {
  return BoundingBox(Vec(x0, y0, z0), Vec(x1, y1, z1));
}

TEST(ClassicBox, ContainsPointsOnTheClosedBoundary) {
  BoundingBox b = box(0, 0, 0, 1, 2, 3);
  EXPECT_TRUE(b.contains(Vec(0.5, 1, 1.5)));
  EXPECT_TRUE(b.contains(Vec(0, 0, 0)));
  EXPECT_TRUE(b.contains(Vec(1, 2, 3)));
  EXPECT_TRUE(b.contains(Vec(1, 0, 1.5)));
  EXPECT_FALSE(b.contains(Vec(1.0001f, 1, 1)));
  EXPECT_FALSE(b.contains(Vec(0.5, -0.0001f, 1)));
  EXPECT_FALSE(b.contains(Vec(0.5, 1, 3.0001f)));
  EXPECT_FALSE(b.contains(Vec(NAN, 1, 1)));
}

TEST(ClassicBox, SplitsTheLongestAxisInTheMiddle) {
  const BoundingBox boxes[3] = {box(0, 0, 0, 4, 2, 1), box(0, -3, 0, 1, 3, 1),
                                box(1, 1, -8, 2, 2, 0)};
  const FLOAT middles[3] = {2, 0, -4};
  for (unsigned axis = 0; axis < 3; ++axis) {
    BoundingBox left, right;
    boxes[axis].split(left, right);
    for (unsigned other = 0; other < 3; ++other) {
      EXPECT_EQ(left.min[other], boxes[axis].min[other]);
      EXPECT_EQ(right.max[other], boxes[axis].max[other]);
      if (other == axis) continue;
      EXPECT_EQ(left.max[other], boxes[axis].max[other]);
      EXPECT_EQ(right.min[other], boxes[axis].min[other]);
    }
    EXPECT_EQ(left.max[axis], middles[axis]) << "axis " << axis;
    EXPECT_EQ(right.min[axis], middles[axis]) << "axis " << axis;
  }
}

TEST(ClassicBox, SplitsTheFirstOfEquallyLongAxes) {
  BoundingBox left, right;
  box(0, 0, 0, 2, 2, 2).split(left, right);
  EXPECT_EQ(left.max[0], 1);
  box(0, 0, 0, 1, 2, 2).split(left, right);
  EXPECT_EQ(left.max[1], 1);
  EXPECT_EQ(left.max[2], 2);
}

TEST(ClassicBox, ContainsATriangleWhenOneVertexIsInside) {
  TriangleSet set;
  set.add(Vec(-5, -5, -5), Vec(0.5, 0.5, 0.5), Vec(5, 5, 5));
  set.add(Vec(-5, -5, -5), Vec(5, 5, 5), Vec(-5, 5, 5));  // crosses, no vertex inside
  set.add(Vec(1, 1, 1), Vec(2, 2, 2), Vec(3, 3, 3));       // a corner touches
  BoundingBox b = box(0, 0, 0, 1, 1, 1);
  EXPECT_TRUE(b.contains(set.pointers[0]));
  EXPECT_FALSE(b.contains(set.pointers[1]));
  EXPECT_TRUE(b.contains(set.pointers[2]));
}

TEST(ClassicBox, SlabTestHitsAndMisses) {
  BoundingBox b = box(-1, -1, -1, 1, 1, 1);
  EXPECT_TRUE(b.intersects(Vec(-5, 0, 0), Vec(1, 0, 0)));
  EXPECT_TRUE(b.intersects(Vec(-5, -5, -5), Vec(1, 1, 1)));
  EXPECT_FALSE(b.intersects(Vec(-5, 0, 0), Vec(-1, 0, 0)));   // box behind the ray
  EXPECT_FALSE(b.intersects(Vec(-5, 3, 0), Vec(1, 0.1, 0)));  // passes above
  EXPECT_TRUE(b.intersects(Vec(-5, 1, 0), Vec(1, 0, 0)));     // grazes the top face
}

TEST(ClassicBox, SlabTestWithRaysParallelToASlab) {
  BoundingBox b = box(-1, -1, -1, 1, 1, 1);
  EXPECT_TRUE(b.intersects(Vec(0, 0, -5), Vec(0, 0, 1)));   // inside the x and y slabs
  EXPECT_FALSE(b.intersects(Vec(2, 0, -5), Vec(0, 0, 1)));  // outside the x slab
  EXPECT_TRUE(b.intersects(Vec(1, 1, -5), Vec(0, 0, 1)));   // along an edge
  EXPECT_FALSE(b.intersects(Vec(1.001f, 0, -5), Vec(0, 0, 1)));
}

TEST(ClassicBox, SlabTestFromInsideTheBox) {
  BoundingBox b = box(-1, -1, -1, 1, 1, 1);
  EXPECT_TRUE(b.intersects(Vec(0, 0, 0), Vec(1, 0, 0)));
  EXPECT_TRUE(b.intersects(Vec(0, 0, 0), Vec(-1, -1, 0)));
  EXPECT_TRUE(b.intersects(Vec(1, 1, 1), Vec(1, 1, 1)));  // leaving from a corner
}

TEST(ClassicBox, SlabTestOfAFlatBox) {
  BoundingBox b = box(-1, 0, -1, 1, 0, 1);
  EXPECT_TRUE(b.intersects(Vec(0, 5, 0), Vec(0, -1, 0)));
  EXPECT_TRUE(b.intersects(Vec(0.3, 5, 0.2), Vec(0, -1, 0.01)));
  EXPECT_FALSE(b.intersects(Vec(0, 5, 0), Vec(0, 1, 0)));
  EXPECT_TRUE(b.intersects(Vec(-5, 0, 0), Vec(1, 0, 0)));  // in the box's plane
}

}  // namespace
}  // namespace classic_test
