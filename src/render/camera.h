#pragma once
// A pinhole camera: an eye and a view plane of pixels. Two kinds:
//  - the course's: eye (0.05, 1, 200) looking through a plane centred at
//    (0.05, 1, 100) spanned by up (0, 1.6, 0) and right (1.6, 0, 0), each
//    pixel sampled at its upper-left corner, with the classic program's
//    arithmetic step by step;
//  - a look-at camera with a vertical field of view that frames a box from
//    the front, slightly from above and to the right, pixels sampled at
//    their centres.

#include "geometry/bounds3.h"

namespace kdtrace {

class Camera {
public:
  static Camera course(int width, int height);
  static Camera lookAt(const Vec3& eye, const Vec3& target, const Vec3& up, float vertical_fov_degrees,
                       int width, int height);
  // A look-at camera that shows the whole box.
  static Camera framing(const Bounds3& box, int width, int height);

  Ray primaryRay(int x, int y) const {
    return {eye_, upper_left_ + right_step_ * static_cast<float>(x) + down_step_ * static_cast<float>(y) - anchor_};
  }

  const Vec3& eye() const { return eye_; }
  Vec3 rightDirection() const { return normalize(right_step_); }
  Vec3 upDirection() const { return -normalize(down_step_); }
  Vec3 viewDirection() const { return normalize(cross(upDirection(), rightDirection())); }

private:
  Vec3 eye_;
  // The upper-left pixel's sample less anchor_ is the first ray's
  // direction. The course's camera keeps the course's arithmetic: a point
  // of the view plane less the eye. A look-at camera holds the direction
  // itself, anchored at zero, so that its rays keep their precision far
  // from the origin (a view plane at distance 1 from an eye at 1e5 would
  // round to steps of a hundredth).
  Vec3 upper_left_, anchor_;
  Vec3 right_step_, down_step_;
};

}  // namespace kdtrace
