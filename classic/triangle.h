// A triangle with per-vertex normals and the course's two ray/triangle
// intersection tests. Both count themselves in the global statistics: every
// call is a test, every call that returns true an intersection found.
#ifndef CLASSIC_TRIANGLE_H
#define CLASSIC_TRIANGLE_H

#include "math.h"
#include "statistics.h"

#include <cmath>

template <typename T>
class Triangle {
public:
  typedef Vector<T, 3> Vec;

  // Rays whose direction is this close to parallel to the triangle's plane
  // (relative to the lengths involved) are rejected.
  static T epsilon() { return T(1e-12); }

  Vec p0, p1, p2;  // vertices, counter-clockwise seen from the front
  Vec n0, n1, n2;  // vertex normals

  Triangle(const Vec& a, const Vec& b, const Vec& c,
           const Vec& na, const Vec& nb, const Vec& nc)
      : p0(a), p1(b), p2(c), n0(na), n1(nb), n2(nc) {}

  // The plain test: the ray's hit with the triangle's plane, then three
  // inside-outside tests against the edges. u and v are the barycentric
  // weights of p0 and p1, from the areas of the sub-triangles opposite
  // them (three square roots).
  bool intersects(const Vec& origin, const Vec& direction,
                  T& t, T& u, T& v) const {
    ++stats.no_ray_triangle_intersection_tests;
    Vec normal, hit;
    if (!hitsPlane(origin, direction, normal, t)) return false;
    hit = origin + direction * t;
    Vec c0, c1, c2;
    if (!insideEdges(normal, hit, c0, c1, c2)) return false;
    T area = normal.length();
    u = c1.length() / area;
    v = c2.length() / area;
    ++stats.no_ray_triangle_intersections_found;
    return true;
  }

  // The optimised test: as the plain one, but a plane hit farther than
  // minimum_t is rejected before any edge test, and the barycentrics are
  // computed last, from ratios of squared lengths (two square roots).
  bool intersects(const Vec& origin, const Vec& direction,
                  T& t, T& u, T& v, T minimum_t) const {
    ++stats.no_ray_triangle_intersection_tests;
    Vec normal, hit;
    if (!hitsPlane(origin, direction, normal, t)) return false;
    if (t > minimum_t) return false;
    hit = origin + direction * t;
    Vec c0, c1, c2;
    if (!insideEdges(normal, hit, c0, c1, c2)) return false;
    T squared_area = normal.squaredLength();
    u = std::sqrt(c1.squaredLength() / squared_area);
    v = std::sqrt(c2.squaredLength() / squared_area);
    ++stats.no_ray_triangle_intersections_found;
    return true;
  }

  // The shading normal at barycentrics (u, v), not normalised.
  Vec interpolatedNormal(T u, T v) const {
    return n0 * u + n1 * v + n2 * (T(1) - u - v);
  }

private:
  // Intersects the ray with the triangle's plane: false for rays (nearly)
  // parallel to it and for hits behind the origin (t < 0).
  bool hitsPlane(const Vec& origin, const Vec& direction,
                 Vec& normal, T& t) const {
    normal = cross(p1 - p0, p2 - p0);
    T denominator = normal.dot(direction);
    T scale = normal.squaredLength() * direction.squaredLength();
    if (!(denominator * denominator > epsilon() * scale)) return false;
    t = (normal.dot(p0) - normal.dot(origin)) / denominator;
    return t >= T(0);
  }

  // True when the hit point lies on the inner side of all three edges
  // (boundaries included). The cross products are kept for the
  // barycentrics.
  bool insideEdges(const Vec& normal, const Vec& hit,
                   Vec& c0, Vec& c1, Vec& c2) const {
    c0 = cross(p1 - p0, hit - p0);
    if (normal.dot(c0) < T(0)) return false;
    c1 = cross(p2 - p1, hit - p1);
    if (normal.dot(c1) < T(0)) return false;
    c2 = cross(p0 - p2, hit - p2);
    return !(normal.dot(c2) < T(0));
  }
};

#endif
