#include "scene/bezier_patch.h"

namespace kdtrace {
namespace {

// The cubic Bernstein polynomials at t.
std::array<float, 4> bernstein(float t) {
  float s = 1 - t;
  return {s * s * s, 3 * t * s * s, 3 * t * t * s, t * t * t};
}

// Their derivatives at t.
std::array<float, 4> bernsteinDerivative(float t) {
  float s = 1 - t;
  return {-3 * s * s, 3 * s * s - 6 * t * s, 6 * t * s - 3 * t * t, 3 * t * t};
}

Vec3 combine(const std::array<std::array<Vec3, 4>, 4>& control,
             const std::array<float, 4>& wu, const std::array<float, 4>& wv) {
  Vec3 sum;
  for (int row = 0; row < 4; ++row)
    for (int column = 0; column < 4; ++column)
      sum += control[row][column] * (wu[row] * wv[column]);
  return sum;
}

}  // namespace

Vec3 BezierPatch::position(float u, float v) const {
  return combine(control, bernstein(u), bernstein(v));
}

Vec3 BezierPatch::derivativeU(float u, float v) const {
  return combine(control, bernsteinDerivative(u), bernstein(v));
}

Vec3 BezierPatch::derivativeV(float u, float v) const {
  return combine(control, bernstein(u), bernsteinDerivative(v));
}

Vec3 BezierPatch::normal(float u, float v) const {
  Vec3 n = cross(derivativeU(u, v), derivativeV(u, v));
  // A step this small moves the evaluation point by far less than the
  // rendering could show, but is large enough for float derivatives.
  constexpr float inward = 1e-3f;
  if (dot(n, n) < 1e-12f) {
    float u_inside = u < 0.5f ? u + inward : u - inward;
    float v_inside = v < 0.5f ? v + inward : v - inward;
    n = cross(derivativeU(u_inside, v_inside), derivativeV(u_inside, v_inside));
  }
  return normalize(n);
}

}  // namespace kdtrace
