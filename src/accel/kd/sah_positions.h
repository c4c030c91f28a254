#pragma once
// The positions where a node's events lie on one axis, with the running
// counts of the SAH sweep (Wald and Havran 2006) up to and at each: the
// sweep's first pass, whose second pass costs a split at every position.
//
// Each triangle has one start or planar event and one end or planar event,
// and at a position ends come before planars before starts (Event's order);
// so the counts before a position are those through the one before it.
// The counts are kept as arrays, one per figure (structure of arrays), so
// that the sweep's loop over positions reads each with vector loads.

#include "accel/kd/event_lanes.h"
#include "accel/kd/sah_event.h"

#include <cstddef>
#include <cstdint>
#include <memory>


namespace kdtrace {

class PositionCounts {
public:
  // The positions of events sorted by position, replacing any before.
  void tally(const EventList& events);

  // How many positions there are.
  std::size_t size() const { return size_; }

  // Position k's key (Event::positionKey), and the events up to and at it:
  // start and planar events (started), planar events, end and planar
  // events (ended). k = -1 gives zero counts, those before the first.
  std::uint32_t key(std::ptrdiff_t k) const { return key_[k + 1]; }
  std::uint32_t started(std::ptrdiff_t k) const { return started_[k + 1]; }
  std::uint32_t planar(std::ptrdiff_t k) const { return planar_[k + 1]; }
  std::uint32_t ended(std::ptrdiff_t k) const { return ended_[k + 1]; }

  // The first position whose key exceeds key (size() if none).
  std::size_t upperBound(std::uint32_t key) const;

private:
  // Room for capacity positions, the zero counts before them, and a
  // vector's width beyond (the tally stores whole vectors).
  void reserve(std::size_t capacity);
  // Where a tally stands: the next event, the record it writes to (the
  // array index, the zero counts being at 0), and the counts before it.
  struct Progress {
    std::size_t event = 0, record = 1;
    std::uint32_t started = 0, planar = 0, ended = 0;
  };
  // Tallies the events from where the tally stands to the last; returns
  // the number of positions.
  std::size_t tallyScalar(const EventList& events, Progress at);
#if KDTRACE_EVENT_VECTORS
  // Tallies events eight at a time while an event follows them.
  Progress tallyVectors(const EventList& events);
#endif

  static constexpr std::size_t kSlack = 8;
  std::unique_ptr<std::uint32_t[]> storage_;
  std::size_t capacity_ = 0, size_ = 0;
  std::uint32_t *key_ = nullptr, *started_ = nullptr, *planar_ = nullptr, *ended_ = nullptr;
};

inline void PositionCounts::reserve(std::size_t capacity) {
  if (storage_ && capacity <= capacity_) return;
  const std::size_t stride = capacity + 1 + kSlack;
  storage_.reset(new std::uint32_t[4 * stride]);
  key_ = storage_.get();
  started_ = key_ + stride;
  planar_ = started_ + stride;
  ended_ = planar_ + stride;
  capacity_ = capacity;
}

inline void PositionCounts::tally(const EventList& events) {
  reserve(events.size());
  key_[0] = started_[0] = planar_[0] = ended_[0] = 0;
#if KDTRACE_EVENT_VECTORS
  size_ = tallyScalar(events, tallyVectors(events));
#else
  size_ = tallyScalar(events, Progress());
#endif
}

// Every event writes the running counts through it to its position's
// record and moves on to the next record only where the position changes,
// so that the last event at a position leaves the counts up to and at it:
// no branch depends on how the events fall.
inline std::size_t PositionCounts::tallyScalar(const EventList& events, Progress at) {
  const std::size_t n = events.size();
  const std::size_t first = at.event;
  std::size_t out = at.record;
  if (first >= n) return out - 1;
  std::uint32_t started = at.started, planar = at.planar, ended = at.ended;
  const auto write = [&](std::size_t i, std::uint32_t key) {
    const EventType type = events[i].type();
    started += type != kEnd;
    planar += type == kPlanar;
    ended += type != kStart;
    key_[out] = key;
    started_[out] = started;
    planar_[out] = planar;
    ended_[out] = ended;
  };
  // Each event's key read once: as the next one's, then as its own.
  std::uint32_t key = events[first].positionKey();
  for (std::size_t i = first; i + 1 < n; ++i) {
    const std::uint32_t next_key = events[i + 1].positionKey();
    write(i, key);
    out += next_key != key;
    key = next_key;
  }
  write(n - 1, key);
  return out;
}

#if KDTRACE_EVENT_VECTORS
// Eight events at a time: their keys and types in eight 32-bit lanes; the
// three counts packed in one lane each (10 bits apiece, at most eight in a
// block) and summed across the lanes in three steps; the lanes of the last
// event at each position (its key differs from the next event's) packed
// together and stored whole (the arrays have a vector's room beyond).
inline PositionCounts::Progress PositionCounts::tallyVectors(const EventList& events) {
  const std::size_t n = events.size();
  const __m256i zero = _mm256_setzero_si256(), one = lanes::broadcast(1), field = lanes::broadcast(0x3ff);
  __m256i started = zero, planar = zero, ended = zero;  // the counts before the block, in every lane
  std::size_t i = 0, out = 1;
  for (; i + 8 < n; i += 8) {
    const EventLanes block(events.begin() + i);
    const __m256i key = block.positionKeys();
    const __m256i next_key = EventLanes(events.begin() + i + 1).positionKeys();
    const __m256i type = block.types();
    // kEnd 0, kPlanar 1, kStart 2: started for 1 and 2, planar for 1,
    // ended for 0 and 1.
    const __m256i is_started = _mm256_min_epu32(type, one);
    const __m256i is_planar = _mm256_and_si256(type, one);
    const __m256i is_ended = _mm256_sub_epi32(one, _mm256_srli_epi32(type, 1));
    __m256i sums = _mm256_or_si256(is_started, _mm256_or_si256(_mm256_slli_epi32(is_planar, 10),
                                                                 _mm256_slli_epi32(is_ended, 20)));
    sums = _mm256_add_epi32(sums, lanes::shiftUp<1>(sums));
    sums = _mm256_add_epi32(sums, lanes::shiftUp<2>(sums));
    sums = _mm256_add_epi32(sums, lanes::shiftUp<4>(sums));
    const __m256i started_through = _mm256_add_epi32(started, _mm256_and_si256(sums, field));
    const __m256i planar_through = _mm256_add_epi32(planar, _mm256_and_si256(_mm256_srli_epi32(sums, 10), field));
    const __m256i ended_through = _mm256_add_epi32(ended, _mm256_srli_epi32(sums, 20));
    const LaneMask last = lanes::notEqual(key, next_key);
    const auto store = [&](std::uint32_t* array, __m256i counts) {
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(array + out), lanes::pack(last, counts));
    };
    store(key_, key);
    store(started_, started_through);
    store(planar_, planar_through);
    store(ended_, ended_through);
    out += lanes::count(last);
    started = lanes::lastLane(started_through);
    planar = lanes::lastLane(planar_through);
    ended = lanes::lastLane(ended_through);
  }
  const auto lane = [](__m256i counts) { return static_cast<std::uint32_t>(_mm256_cvtsi256_si32(counts)); };
  return {i, out, lane(started), lane(planar), lane(ended)};
}
#endif

// A binary search without branches (each halving a conditional move): the
// key searched for, a node's middle, falls anywhere among the positions, so
// std::upper_bound's branches were mispredicted half the time.
inline std::size_t PositionCounts::upperBound(std::uint32_t key) const {
  if (size_ == 0) return 0;
  const std::uint32_t* first = key_ + 1;
  const std::uint32_t* base = first;
  for (std::size_t n = size_; n > 1; n -= n / 2) base = base[n / 2] <= key ? base + n / 2 : base;
  return static_cast<std::size_t>(base - first) + (*base <= key);
}

}  // namespace kdtrace
