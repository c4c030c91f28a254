#pragma once
// An axis-aligned box with closed bounds, and the slab test.

#include "geometry/ray.h"

#include <algorithm>
#include <limits>
#include <utility>

namespace kdtrace {

// A relative slack of sixteen units in the last place, by which ray
// intervals are widened wherever rounding must not lose a ray that grazes a
// box or a split plane, nor a node that holds a hit at exactly the nearest
// t. Sixteen rather than four: the course camera's ray (66, 72) passes some
// 5e-7 from the teapot's vertex (-1.5, 2.4, 0), and the Möller-Trumbore test
// with fused products has it hit a triangle at that corner, in a cell the
// ray misses by about four units of its t. Brute force, testing every
// triangle, finds that hit, and so must the trees.
constexpr float kSlabSlack = 1 + 16 * std::numeric_limits<float>::epsilon();

// The relative slack by which a node that begins beyond the nearest hit so
// far is still searched. A triangle test's t and a split plane's differ by
// rounding, and a triangle hit at the same t in the node beyond the plane
// must still be found, for ties to go to the highest index: the
// watertight test's t for a hit on a split plane came out 12 units in the
// last place before the plane's, beyond kSlabSlack.
constexpr float kHitSlack = 1 + 32 * std::numeric_limits<float>::epsilon();

struct Bounds3 {
  // The empty box: extending it by anything gives that thing's box.
  Vec3 lo{std::numeric_limits<float>::infinity(), std::numeric_limits<float>::infinity(),
          std::numeric_limits<float>::infinity()};
  Vec3 hi{-std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
          -std::numeric_limits<float>::infinity()};

  Bounds3() = default;
  Bounds3(const Vec3& lo, const Vec3& hi) : lo(lo), hi(hi) {}

  bool isEmpty() const { return !(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z); }

  // NaN coordinates never enter the box.
  void extend(const Vec3& p) {
    for (int axis = 0; axis < 3; ++axis) {
      if (p[axis] < lo[axis]) lo[axis] = p[axis];
      if (p[axis] > hi[axis]) hi[axis] = p[axis];
    }
  }

  // An empty b changes nothing (its corners, infinities the wrong way
  // round, would otherwise make the box the whole space).
  void extend(const Bounds3& b) {
    if (b.isEmpty()) return;
    extend(b.lo);
    extend(b.hi);
  }

  // Inside, not on a side (NaN never is).
  bool holdsStrictly(const Vec3& p) const {
    return lo.x < p.x && p.x < hi.x && lo.y < p.y && p.y < hi.y && lo.z < p.z && p.z < hi.z;
  }

  Vec3 extent() const { return hi - lo; }

  float surfaceArea() const {
    if (isEmpty()) return 0;
    Vec3 d = extent();
    return 2 * (d.x * d.y + d.y * d.z + d.z * d.x);
  }

  // The longest axis; the first of equally long ones.
  int longestAxis() const {
    Vec3 d = extent();
    int axis = 0;
    if (d.y > d[axis]) axis = 1;
    if (d.z > d[axis]) axis = 2;
    return axis;
  }

  // The box's parts below and above the plane at position on the axis.
  std::pair<Bounds3, Bounds3> halves(int axis, float position) const {
    std::pair<Bounds3, Bounds3> parts{*this, *this};
    parts.first.hi[axis] = parts.second.lo[axis] = position;
    return parts;
  }

  // The common part of two boxes (empty when they do not meet).
  static Bounds3 intersection(const Bounds3& a, const Bounds3& b) {
    Bounds3 r;
    for (int axis = 0; axis < 3; ++axis) {
      r.lo[axis] = std::max(a.lo[axis], b.lo[axis]);
      r.hi[axis] = std::min(a.hi[axis], b.hi[axis]);
    }
    return r;
  }

  // The slab test: the parameter interval [t_enter, t_exit] within
  // [0, t_max] where the ray is inside the box; false when it is empty. The
  // far end is widened by kSlabSlack so that rounding never loses a ray
  // grazing the box (the classic program's test, to the bit, so that both
  // count the same intersection tests). Always inlined: it is every
  // ordered query's first step, where half the benchmark's primary rays
  // end, and called, it handed the interval back through memory (single
  // rays 0.97 to 0.99 of the time inlined).
  [[gnu::always_inline]] bool intersect(const Ray& ray, float t_max, float& t_enter, float& t_exit) const {
    t_enter = 0;
    t_exit = t_max;
    for (int axis = 0; axis < 3; ++axis) {
      float d = ray.direction[axis];
      if (d == 0) {
        if (!(lo[axis] <= ray.origin[axis] && ray.origin[axis] <= hi[axis])) return false;
        continue;
      }
      float t_near = (lo[axis] - ray.origin[axis]) / d;
      float t_far = (hi[axis] - ray.origin[axis]) / d;
      if (t_near > t_far) std::swap(t_near, t_far);
      t_enter = std::max(t_enter, t_near);
      t_exit = std::min(t_exit, t_far * kSlabSlack);
      if (!(t_enter <= t_exit)) return false;
    }
    return true;
  }
};

}  // namespace kdtrace
