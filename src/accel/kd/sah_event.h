#pragma once
// An event of the SAH build (Wald and Havran 2006): where a triangle's box
// begins or ends on one axis, or lies flat. Eight bytes that sort as one
// integer: the position's bits made monotonic, then the type, then the
// triangle. So the events sort by position, at one position ends before
// planars before starts (which the sweep relies on), and ties fall to the
// triangle, an order that does not depend on how the events came.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <memory_resource>
#include <utility>

namespace kdtrace {

enum EventType : std::uint8_t { kEnd = 0, kPlanar = 1, kStart = 2 };

class Event {
public:
  // Triangle indices below this fit beside the type.
  static constexpr std::uint32_t kTriangleLimit = 1u << 30;
  // Where the type lies in the key: above the triangle, below the position.
  static constexpr int kTypeShift = 30;

  // Uninitialized, so that a buffer of events is not cleared before it is
  // filled (see EventList).
  Event() = default;
  Event(float position, std::uint32_t triangle, EventType type)
      : key_(std::uint64_t(monotonic(position)) << 32 | std::uint64_t(type) << kTypeShift | triangle) {}

  float position() const { return positionOf(positionKey()); }
  // Ordered as the positions are, equal for equal ones (-0 is stored as
  // +0): positions compare as these keys without being decoded.
  std::uint32_t positionKey() const { return static_cast<std::uint32_t>(key_ >> 32); }
  static std::uint32_t keyOf(float position) { return monotonic(position); }
  // The position of a key (the inverse of keyOf).
  static float positionOf(std::uint32_t key) {
    // Keys with the top bit were positive (clear it), the others negative
    // (flip all bits); without a branch, for the sweep's SIMD loop.
    const std::uint32_t bits = key ^ (((key >> 31) - 1u) | 0x80000000u);
    float x;
    std::memcpy(&x, &bits, sizeof x);
    return x;
  }
  EventType type() const { return static_cast<EventType>((key_ >> kTypeShift) & 3u); }
  std::uint32_t triangle() const { return static_cast<std::uint32_t>(key_) & (kTriangleLimit - 1); }

  bool operator<(const Event& o) const { return key_ < o.key_; }
  // The whole key, position bits, type and triangle.
  std::uint64_t key() const { return key_; }

private:
  // A float's bits as an unsigned integer that orders as the float does
  // (finite values; -0 becomes +0 first, as they compare equal).
  static std::uint32_t monotonic(float x) {
    x += 0.0f;
    std::uint32_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    return (bits & 0x80000000u) ? ~bits : bits | 0x80000000u;
  }

  std::uint64_t key_;
};
static_assert(sizeof(Event) == 8, "events are eight bytes");

// A node's events on one axis, in order: a buffer allocated once with room
// for all that can come, filled without the checks of growing a vector and
// without clearing it first. Writing up to eight events past the capacity
// is allowed (the buffer has room for them), so that a loop can write every
// event, or a vector of eight, and advance only past those it keeps. The
// buffer comes from a memory resource: a build's pool, where a node's lists
// are made and freed node after node, or the heap.
class EventList {
public:
  EventList() = default;
  explicit EventList(std::size_t capacity, std::pmr::memory_resource* resource = std::pmr::new_delete_resource())
      : resource_(resource), events_(allocate(resource, capacity)), capacity_(capacity) {}
  EventList(EventList&& other) noexcept { swap(other); }
  EventList& operator=(EventList&& other) noexcept {
    EventList(std::move(other)).swap(*this);
    return *this;
  }
  ~EventList() {
    if (events_ != nullptr) resource_->deallocate(events_, bytes(capacity_), alignof(Event));
  }

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  std::size_t capacity() const { return capacity_; }
  Event* data() { return events_; }
  const Event* begin() const { return events_; }
  const Event* end() const { return events_ + size_; }
  const Event& operator[](std::size_t i) const { return events_[i]; }
  const Event& front() const { return events_[0]; }
  const Event& back() const { return events_[size_ - 1]; }

  void push_back(const Event& e) { events_[size_++] = e; }
  // Empties the list, keeping its buffer if it has room for capacity
  // events (a list reused node after node).
  void clear(std::size_t capacity) {
    if (capacity_ < capacity || events_ == nullptr) *this = EventList(capacity, resource_);
    size_ = 0;
  }
  // Sets the size after writing through data(); at most the capacity.
  void resize(std::size_t size) { size_ = size; }

  // Sorts events that were appended in the order of their triangles (as
  // the first events of a build are), as std::sort would: a stable radix
  // sort over the position and type bits alone, since the triangle bits
  // are in order already, and over those of them that differ between the
  // events. At most three passes over millions of events take a fraction
  // of the time of comparison sorting them.
  void sortFromTriangleOrder();

private:
  static constexpr std::size_t kSlack = 8;
  static std::size_t bytes(std::size_t capacity) { return (capacity + kSlack) * sizeof(Event); }
  static Event* allocate(std::pmr::memory_resource* resource, std::size_t capacity) {
    return static_cast<Event*>(resource->allocate(bytes(capacity), alignof(Event)));
  }
  void swap(EventList& other) noexcept {
    std::swap(resource_, other.resource_);
    std::swap(events_, other.events_);
    std::swap(size_, other.size_);
    std::swap(capacity_, other.capacity_);
  }

  std::pmr::memory_resource* resource_ = std::pmr::new_delete_resource();
  Event* events_ = nullptr;
  std::size_t size_ = 0, capacity_ = 0;
};

inline void EventList::sortFromTriangleOrder() {
  if (size_ < 2) return;
  // Only the bits that differ between the events need sorting: those from
  // the type's (30) up to the highest that differs, which for a node's
  // events, lying within its box, leave out the positions' common sign,
  // exponent and leading mantissa. They are sorted in as few digits of at
  // most 12 bits as will do, the digits as wide as each other.
  std::uint64_t differing = 0;
  for (std::size_t i = 1; i < size_; ++i) differing |= events_[i].key() ^ events_[0].key();
  differing >>= Event::kTypeShift;
  if (differing == 0) return;  // the triangles' order is the order
  const int bits = 64 - __builtin_clzll(differing);
  constexpr int kMaxDigitBits = 12;
  const int passes = (bits + kMaxDigitBits - 1) / kMaxDigitBits;
  const int digit_bits = (bits + passes - 1) / passes;
  const std::size_t buckets = std::size_t(1) << digit_bits;
  std::unique_ptr<std::uint32_t[]> counts(new std::uint32_t[passes * buckets]());
  const auto digit = [&](const Event& e, int pass) {
    return static_cast<std::size_t>(e.key() >> (Event::kTypeShift + pass * digit_bits)) & (buckets - 1);
  };
  for (std::size_t i = 0; i < size_; ++i)
    for (int pass = 0; pass < passes; ++pass) ++counts[pass * buckets + digit(events_[i], pass)];
  EventList sorted(capacity_, resource_);
  for (int pass = 0; pass < passes; ++pass) {
    std::uint32_t* bucket = &counts[pass * buckets];
    if (bucket[digit(events_[0], pass)] == size_) continue;  // one digit for all: in order
    std::uint32_t start = 0;
    for (std::size_t b = 0; b < buckets; ++b) {
      const std::uint32_t n = bucket[b];
      bucket[b] = start;
      start += n;
    }
    for (std::size_t i = 0; i < size_; ++i) sorted.events_[bucket[digit(events_[i], pass)]++] = events_[i];
    std::swap(events_, sorted.events_);
  }
}

}  // namespace kdtrace
