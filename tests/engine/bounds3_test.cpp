// Bounds3's growing and meeting of boxes, the empty box included.

#include "geometry/bounds3.h"

#include <gtest/gtest.h>

namespace kdtrace {
namespace {

TEST(Bounds3, ExtendingByAnEmptyBoxChangesNothing) {
  Bounds3 box({0, 1, 2}, {3, 4, 5});
  box.extend(Bounds3());
  EXPECT_EQ(box.lo.x, 0);
  EXPECT_EQ(box.lo.z, 2);
  EXPECT_EQ(box.hi.y, 4);
  EXPECT_EQ(box.hi.z, 5);

  Bounds3 empty;
  empty.extend(Bounds3());
  EXPECT_TRUE(empty.isEmpty());
}

TEST(Bounds3, ExtendingTheEmptyBoxGivesTheOtherBox) {
  Bounds3 box;
  box.extend(Bounds3({-1, -2, -3}, {1, 2, 3}));
  EXPECT_FALSE(box.isEmpty());
  EXPECT_EQ(box.lo.y, -2);
  EXPECT_EQ(box.hi.z, 3);
}

TEST(Bounds3, BoxesApartMeetInAnEmptyBox) {
  EXPECT_TRUE(Bounds3::intersection(Bounds3({0, 0, 0}, {1, 1, 1}), Bounds3({2, 0, 0}, {3, 1, 1})).isEmpty());
  const Bounds3 common = Bounds3::intersection(Bounds3({0, 0, 0}, {2, 2, 2}), Bounds3({1, -1, 1}, {3, 1, 3}));
  EXPECT_EQ(common.lo.x, 1);
  EXPECT_EQ(common.lo.y, 0);
  EXPECT_EQ(common.hi.y, 1);
  EXPECT_EQ(common.hi.z, 2);
}

}  // namespace
}  // namespace kdtrace
