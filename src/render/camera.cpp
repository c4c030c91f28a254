#include "render/camera.h"

#include <algorithm>
#include <cmath>

namespace kdtrace {

Camera Camera::course(int width, int height) {
  const Vec3 centre(0.05f, 1.0f, 100), up(0, 1.6f, 0), right(1.6f, 0, 0);
  Camera camera;
  camera.eye_ = Vec3(0.05f, 1.0f, 200);
  camera.anchor_ = camera.eye_;
  camera.upper_left_ = centre - right + up;
  camera.right_step_ = normalize(right) * (2 * length(right) / static_cast<float>(width));
  camera.down_step_ = normalize(up * -1) * (2 * length(up) / static_cast<float>(height));
  return camera;
}

Camera Camera::lookAt(const Vec3& eye, const Vec3& target, const Vec3& up, float vertical_fov_degrees,
                      int width, int height) {
  const Vec3 forward = normalize(target - eye);
  const Vec3 right = normalize(cross(forward, up));
  const Vec3 true_up = cross(right, forward);
  const float half_height = std::tan(vertical_fov_degrees * 3.14159265f / 360);
  const float half_width = half_height * static_cast<float>(width) / static_cast<float>(height);
  Camera camera;
  camera.eye_ = eye;
  camera.right_step_ = right * (2 * half_width / static_cast<float>(width));
  camera.down_step_ = true_up * (-2 * half_height / static_cast<float>(height));
  // Towards the plane at distance 1; half a pixel in, so that pixels are
  // sampled at their centres.
  camera.upper_left_ =
      forward - right * half_width + true_up * half_height + (camera.right_step_ + camera.down_step_) * 0.5f;
  return camera;
}

Camera Camera::framing(const Bounds3& box, int width, int height) {
  constexpr float fov = 40;
  const Vec3 centre = (box.lo + box.hi) * 0.5f;
  const float radius = std::max(length(box.extent()) * 0.5f, 1e-6f);
  // Far enough that the bounding sphere fits the narrower field of view.
  const float aspect = static_cast<float>(width) / static_cast<float>(height);
  const float half_fov = fov * 3.14159265f / 360;
  const float narrower = aspect < 1 ? std::atan(std::tan(half_fov) * aspect) : half_fov;
  const float distance = radius / std::sin(narrower);
  const Vec3 direction = normalize(Vec3(0.35f, 0.3f, 1));
  return lookAt(centre + direction * distance, centre, Vec3(0, 1, 0), fov, width, height);
}

}  // namespace kdtrace
