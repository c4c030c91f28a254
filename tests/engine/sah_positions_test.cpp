// The sweep's first pass: the positions of a node's sorted events and the
// running counts at each must be those of counting event by event, for
// lists of every length around the vector tally's blocks of eight, with
// runs of equal positions that cross the blocks' edges.

#include "accel/kd/sah_positions.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

namespace kdtrace::testing {
namespace {

struct Expected {
  std::uint32_t key, started, planar, ended;
};

// One record per position, counted one event at a time.
std::vector<Expected> countOneByOne(const std::vector<Event>& events) {
  std::vector<Expected> positions;
  std::uint32_t started = 0, planar = 0, ended = 0;
  for (const Event& e : events) {
    started += e.type() != kEnd;
    planar += e.type() == kPlanar;
    ended += e.type() != kStart;
    if (positions.empty() || positions.back().key != e.positionKey()) positions.push_back({e.positionKey(), 0, 0, 0});
    positions.back() = {e.positionKey(), started, planar, ended};
  }
  return positions;
}

TEST(SahPositions, TallyEqualsCountingOneByOne) {
  std::mt19937 random(3);
  std::uniform_int_distribution<int> type(0, 2);
  PositionCounts counts;  // reused, as the build reuses it node after node
  for (std::size_t n = 0; n <= 70; ++n) {
    for (int spread : {1, 3, 40}) {  // positions shared by many events, a few, or hardly any
      std::uniform_int_distribution<int> grid(0, spread);
      EventList list(n);
      std::vector<Event> events;
      for (std::uint32_t t = 0; t < n; ++t)
        events.emplace_back(static_cast<float>(grid(random)), t, static_cast<EventType>(type(random)));
      std::sort(events.begin(), events.end());
      for (const Event& e : events) list.push_back(e);
      counts.tally(list);
      const std::vector<Expected> expected = countOneByOne(events);
      ASSERT_EQ(counts.size(), expected.size()) << "n " << n << " spread " << spread;
      EXPECT_EQ(counts.started(-1), 0u);
      EXPECT_EQ(counts.planar(-1), 0u);
      EXPECT_EQ(counts.ended(-1), 0u);
      for (std::size_t k = 0; k < expected.size(); ++k) {
        const auto i = static_cast<std::ptrdiff_t>(k);
        ASSERT_EQ(counts.key(i), expected[k].key) << "n " << n << " at " << k;
        ASSERT_EQ(counts.started(i), expected[k].started) << "n " << n << " at " << k;
        ASSERT_EQ(counts.planar(i), expected[k].planar) << "n " << n << " at " << k;
        ASSERT_EQ(counts.ended(i), expected[k].ended) << "n " << n << " at " << k;
      }
      // The search for a key: at every position, just before and after it.
      std::vector<std::uint32_t> keys;
      for (const Expected& e : expected) keys.push_back(e.key);
      for (const std::uint32_t key : keys)
        for (const std::uint32_t probe : {key - 1, key, key + 1})
          ASSERT_EQ(counts.upperBound(probe),
                    static_cast<std::size_t>(std::upper_bound(keys.begin(), keys.end(), probe) - keys.begin()))
              << "n " << n << " key " << probe;
      EXPECT_EQ(counts.upperBound(0), 0u);
    }
  }
}

}  // namespace
}  // namespace kdtrace::testing
