// A small fixed-size vector, the course ray tracer's only mathematics.
//
// FLOAT selects the precision of the whole program: float unless the
// command line says otherwise (-D FLOAT=double).
#ifndef CLASSIC_MATH_H
#define CLASSIC_MATH_H

#include <cmath>

#ifndef FLOAT
#define FLOAT float
#endif

template <typename T, unsigned N>
class Vector {
public:
  T element[N];

  Vector() {
    for (unsigned i = 0; i < N; ++i) element[i] = T(0);
  }

  Vector(T x, T y, T z) {
    T values[3] = {x, y, z};
    for (unsigned i = 0; i < N; ++i) element[i] = i < 3 ? values[i] : T(0);
  }

  T& operator[](unsigned i) { return element[i]; }
  const T& operator[](unsigned i) const { return element[i]; }

  Vector operator+(const Vector& other) const {
    Vector result;
    for (unsigned i = 0; i < N; ++i) result[i] = element[i] + other[i];
    return result;
  }

  Vector operator-(const Vector& other) const {
    Vector result;
    for (unsigned i = 0; i < N; ++i) result[i] = element[i] - other[i];
    return result;
  }

  Vector operator*(T factor) const {
    Vector result;
    for (unsigned i = 0; i < N; ++i) result[i] = element[i] * factor;
    return result;
  }

  T dot(const Vector& other) const {
    T sum = T(0);
    for (unsigned i = 0; i < N; ++i) sum += element[i] * other[i];
    return sum;
  }

  T squaredLength() const { return dot(*this); }

  T length() const { return std::sqrt(squaredLength()); }

  Vector normalized() const { return *this * (T(1) / length()); }
};

// The cross product exists in three dimensions only.
template <typename T>
Vector<T, 3> cross(const Vector<T, 3>& a, const Vector<T, 3>& b) {
  return Vector<T, 3>(a[1] * b[2] - a[2] * b[1],
                      a[2] * b[0] - a[0] * b[2],
                      a[0] * b[1] - a[1] * b[0]);
}

#endif
