#pragma once
// A mailbox (Amanatides and Woo 1987): remembers, per triangle, the last
// ray that tested it, so that a triangle stored in several leaves is tested
// once per ray. Skipping a repeated test is safe because a ray's search
// range only shrinks: a test that failed once fails again.
//
// One mailbox per thread; a stamp per triangle makes "seen" exact, unlike
// hashed mailboxes that forget under collisions.

#include <algorithm>
#include <cstdint>
#include <vector>

namespace kdtrace {

class Mailbox {
public:
  explicit Mailbox(std::size_t triangles = 0) : stamps_(triangles, 0) {}

  // Starts a new ray: every triangle counts as unseen again.
  void nextRay() {
    if (++ray_ == 0) {  // the stamp wrapped around after 2^32 rays
      std::fill(stamps_.begin(), stamps_.end(), 0u);
      ray_ = 1;
    }
  }

  // True the first time the current ray meets the triangle.
  bool firstVisit(std::uint32_t triangle) {
    if (stamps_[triangle] == ray_) return false;
    stamps_[triangle] = ray_;
    return true;
  }

private:
  std::vector<std::uint32_t> stamps_;
  std::uint32_t ray_ = 0;
};

}  // namespace kdtrace
