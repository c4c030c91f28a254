#pragma once
// The course's camera: the eye at (0.05, 1, 200) looks through a view plane
// centred at (0.05, 1, 100), spanned by up (0, 1.6, 0) and right (1.6, 0, 0).
// Pixel (x, y) is sampled at its upper-left corner, as in the course.

#include "geometry/ray.h"

namespace kdtrace {

class CourseCamera {
public:
  CourseCamera(int width, int height) {
    const Vec3 centre(0.05f, 1.0f, 100), up(0, 1.6f, 0), right(1.6f, 0, 0);
    upper_left_ = centre - right + up;
    right_step_ = normalize(right) * (2 * length(right) / static_cast<float>(width));
    down_step_ = normalize(-up) * (2 * length(up) / static_cast<float>(height));
  }

  Ray primaryRay(int x, int y) const {
    return {eye_, upper_left_ + right_step_ * static_cast<float>(x) +
                      down_step_ * static_cast<float>(y) - eye_};
  }

private:
  Vec3 eye_{0.05f, 1.0f, 200};
  Vec3 upper_left_, right_step_, down_step_;
};

}  // namespace kdtrace
