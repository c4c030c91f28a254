// The SAH build's events: eight bytes that sort as one integer must sort as
// the sweep needs them (by position; at one position ends, then planars,
// then starts) and give back exactly what they were made of.

#include "accel/kd/sah_event.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace kdtrace::testing {
namespace {

TEST(SahEvent, KeepsPositionTypeAndTriangle) {
  for (float position : {0.0f, -0.0f, 1.5f, -1.5f, 1e-38f, -1e-38f, 3e38f, -3e38f}) {
    const Event e(position, Event::kTriangleLimit - 1, kPlanar);
    EXPECT_EQ(e.position(), position);
    EXPECT_EQ(e.type(), kPlanar);
    EXPECT_EQ(e.triangle(), Event::kTriangleLimit - 1);
  }
  // -0 is +0: the two compare equal, so they must be one position.
  EXPECT_EQ(Event(-0.0f, 1, kEnd).positionKey(), Event(0.0f, 2, kStart).positionKey());
  EXPECT_FALSE(std::signbit(Event(-0.0f, 1, kEnd).position()));
}

TEST(SahEvent, SortsByPositionThenEndsPlanarsStarts) {
  std::mt19937 random(5);
  std::uniform_int_distribution<int> grid(-20, 20), type(0, 2);
  std::vector<Event> events;
  for (std::uint32_t i = 0; i < 2000; ++i)
    events.emplace_back(static_cast<float>(grid(random)) * 0.25f, i, static_cast<EventType>(type(random)));
  std::sort(events.begin(), events.end());
  for (std::size_t i = 1; i < events.size(); ++i) {
    const Event &a = events[i - 1], &b = events[i];
    ASSERT_LE(a.position(), b.position());
    if (a.position() == b.position()) {
      ASSERT_EQ(a.positionKey(), b.positionKey());
      ASSERT_LE(a.type(), b.type());
      if (a.type() == b.type()) ASSERT_LT(a.triangle(), b.triangle());
    }
    EXPECT_EQ(a.positionKey() < b.positionKey(), a.position() < b.position());
  }
  EXPECT_LT(Event::keyOf(-1.0f), Event::keyOf(0.5f));
  EXPECT_LT(Event::keyOf(std::numeric_limits<float>::lowest()), Event::keyOf(-1.0f));
}

// The build's first sort takes events appended triangle by triangle and
// must leave them as a full comparison sort does.
TEST(SahEvent, RadixSortFromTriangleOrderEqualsComparisonSort) {
  std::mt19937 random(11);
  std::uniform_int_distribution<int> grid(-300, 300), type(0, 2);
  std::uniform_real_distribution<float> wide(-1e30f, 1e30f);
  for (std::size_t n : {0, 1, 7, 5000}) {
    EventList list(2 * n);
    std::vector<Event> expected;
    for (std::uint32_t t = 0; t < n; ++t) {
      // Two events per triangle, many sharing a position, some far apart.
      const float a = t % 5 == 0 ? wide(random) : static_cast<float>(grid(random)) * 0.125f;
      for (const Event& e : {Event(a, t, static_cast<EventType>(type(random))), Event(-a, t, kEnd)}) {
        list.push_back(e);
        expected.push_back(e);
      }
    }
    list.sortFromTriangleOrder();
    std::sort(expected.begin(), expected.end());
    ASSERT_EQ(list.size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i) ASSERT_EQ(list[i].key(), expected[i].key()) << "n " << n << " at " << i;
  }
}

// Events that all share the top digit (positions of one sign and
// exponent) skip that pass and must still come out sorted.
TEST(SahEvent, RadixSortWithOneTopDigit) {
  EventList list(64);
  std::vector<Event> expected;
  for (std::uint32_t t = 0; t < 64; ++t) {
    const Event e(1.0f + static_cast<float>((t * 37) % 64) / 1024.0f, t, t % 2 ? kStart : kEnd);
    list.push_back(e);
    expected.push_back(e);
  }
  list.sortFromTriangleOrder();
  std::sort(expected.begin(), expected.end());
  for (std::size_t i = 0; i < expected.size(); ++i) ASSERT_EQ(list[i].key(), expected[i].key());
}

// The sort keys only the bits that differ between the events: events in a
// narrow range (a node's box), of one type or all three, or all at one
// position, need one or two digits, or none, and must come out sorted.
TEST(SahEvent, RadixSortOfNarrowRanges) {
  std::mt19937 random(17);
  std::uniform_int_distribution<int> type(0, 2);
  for (float width : {0.0f, 1e-6f, 1e-4f, 1e-2f, 1.0f}) {
    for (bool one_type : {true, false}) {
      std::uniform_real_distribution<float> near(1.0f, 1.0f + width);
      EventList list(3000);
      std::vector<Event> expected;
      for (std::uint32_t t = 0; t < 3000; ++t) {
        const Event e(near(random), t, one_type ? kStart : static_cast<EventType>(type(random)));
        list.push_back(e);
        expected.push_back(e);
      }
      list.sortFromTriangleOrder();
      std::sort(expected.begin(), expected.end());
      for (std::size_t i = 0; i < expected.size(); ++i)
        ASSERT_EQ(list[i].key(), expected[i].key()) << "width " << width << " at " << i;
    }
  }
}

}  // namespace
}  // namespace kdtrace::testing
