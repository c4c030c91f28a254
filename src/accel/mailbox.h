#pragma once
// A mailbox (Amanatides and Woo 1987): remembers, per triangle, the last
// ray that tested it, so that a triangle stored in several leaves is tested
// once per ray. Skipping a repeated test is safe because a ray's search
// range only shrinks: a test that failed once fails again.
//
// One mailbox per thread; a stamp per triangle makes "seen" exact, unlike
// hashed mailboxes that forget under collisions.

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>

namespace kdtrace {

class Mailbox {
public:
  // The stamps are allocated on the first look, zeroed by calloc: a
  // thread's mailbox then costs nothing where its traversal never looks
  // (the leaf blocks' test does not). Allocating them up front would not
  // do: after the first large block is freed glibc serves the next from
  // its heap and clears it, four bytes per triangle per thread for every
  // image, through the cache.
  explicit Mailbox(std::size_t triangles = 0) : size_(triangles) {}

  // Starts a new ray: every triangle counts as unseen again.
  void nextRay() {
    if (++ray_ == 0) {  // the stamp wrapped around after 2^32 rays
      if (stamps_) std::memset(stamps_.get(), 0, size_ * sizeof(std::uint32_t));
      ray_ = 1;
    }
  }

  // True the first time the current ray meets the triangle.
  bool firstVisit(std::uint32_t triangle) {
    if (!stamps_) allocate();
    if (stamps_.get()[triangle] == ray_) return false;
    stamps_.get()[triangle] = ray_;
    return true;
  }

private:
  [[gnu::cold, gnu::noinline]] void allocate() {
    stamps_.reset(static_cast<std::uint32_t*>(std::calloc(size_, sizeof(std::uint32_t))));
    if (!stamps_) throw std::bad_alloc();
  }

  struct Free {
    void operator()(std::uint32_t* p) const { std::free(p); }
  };
  std::unique_ptr<std::uint32_t, Free> stamps_;
  std::size_t size_;
  std::uint32_t ray_ = 0;
};

}  // namespace kdtrace
