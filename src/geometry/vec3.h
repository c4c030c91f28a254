#pragma once
// A three-component vector of floats: points, directions and normals.

#include <algorithm>
#include <cmath>

namespace kdtrace {

struct Vec3 {
  float x = 0, y = 0, z = 0;

  constexpr Vec3() = default;
  constexpr Vec3(float x, float y, float z) : x(x), y(y), z(z) {}

  constexpr float operator[](int axis) const {
    return axis == 0 ? x : axis == 1 ? y : z;
  }
  float& operator[](int axis) { return axis == 0 ? x : axis == 1 ? y : z; }

  constexpr Vec3 operator+(const Vec3& o) const { return {x + o.x, y + o.y, z + o.z}; }
  constexpr Vec3 operator-(const Vec3& o) const { return {x - o.x, y - o.y, z - o.z}; }
  constexpr Vec3 operator-() const { return {-x, -y, -z}; }
  constexpr Vec3 operator*(float s) const { return {x * s, y * s, z * s}; }
  Vec3& operator+=(const Vec3& o) { return *this = *this + o; }
};

constexpr Vec3 operator*(float s, const Vec3& v) { return v * s; }

constexpr float dot(const Vec3& a, const Vec3& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

constexpr Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// sqrt(dot(v, v)), unless the squares overflow or underflow (components
// beyond about 1e19, or all below about 1e-19): then v is scaled by its
// largest component first.
inline float length(const Vec3& v) {
  const float l = std::sqrt(dot(v, v));
  if (std::isfinite(l) && (l > 0 || (v.x == 0 && v.y == 0 && v.z == 0))) return l;
  const float m = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
  if (!(m > 0) || !std::isfinite(m)) return l;
  const Vec3 w{v.x / m, v.y / m, v.z / m};
  return m * std::sqrt(dot(w, w));
}

// The unit vector along v; the zero vector stays zero.
inline Vec3 normalize(const Vec3& v) {
  float l = length(v);
  return l > 0 ? v * (1 / l) : v;
}

}  // namespace kdtrace
