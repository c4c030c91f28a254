#pragma once
// The watertight ray/triangle test of Woop, Benthin and Wald, "Watertight
// Ray/Triangle Intersection" (JCGT 2013). The triangle is moved into a
// space where the ray runs along +z from the origin; there the edge
// functions are exact in sign for points on a shared edge, so a ray can
// never slip between two triangles of a closed mesh. Edge functions that
// come out exactly zero are recomputed in double precision.

#include "geometry/ray.h"

#include <cmath>
#include <utility>

namespace kdtrace {

struct WatertightTest {
  // The ray's shear, computed once per ray.
  struct Prepared {
    Vec3 origin;
    int kx, ky, kz;      // the axes, kz the dominant one of the direction
    float sx, sy, sz;    // the shear that maps the direction onto +z
  };

  static Prepared prepare(const Ray& ray) {
    Prepared p;
    p.origin = ray.origin;
    const Vec3& d = ray.direction;
    p.kz = std::abs(d.x) > std::abs(d.y) ? (std::abs(d.x) > std::abs(d.z) ? 0 : 2)
                                         : (std::abs(d.y) > std::abs(d.z) ? 1 : 2);
    p.kx = (p.kz + 1) % 3;
    p.ky = (p.kx + 1) % 3;
    // Keep the winding: swap x and y when the dominant component is negative.
    if (d[p.kz] < 0) std::swap(p.kx, p.ky);
    p.sx = d[p.kx] / d[p.kz];
    p.sy = d[p.ky] / d[p.kz];
    p.sz = 1 / d[p.kz];
    return p;
  }

  static bool intersect(const Prepared& ray, const Vec3& a, const Vec3& b, const Vec3& c,
                        float t_max, Hit& hit) {
    const Vec3 A = a - ray.origin, B = b - ray.origin, C = c - ray.origin;
    const float ax = A[ray.kx] - ray.sx * A[ray.kz], ay = A[ray.ky] - ray.sy * A[ray.kz];
    const float bx = B[ray.kx] - ray.sx * B[ray.kz], by = B[ray.ky] - ray.sy * B[ray.kz];
    const float cx = C[ray.kx] - ray.sx * C[ray.kz], cy = C[ray.ky] - ray.sy * C[ray.kz];
    float u = cx * by - cy * bx;  // opposite a
    float v = ax * cy - ay * cx;  // opposite b
    float w = bx * ay - by * ax;  // opposite c
    if (u == 0 || v == 0 || w == 0) {
      u = static_cast<float>(double(cx) * double(by) - double(cy) * double(bx));
      v = static_cast<float>(double(ax) * double(cy) - double(ay) * double(cx));
      w = static_cast<float>(double(bx) * double(ay) - double(by) * double(ax));
    }
    // Two-sided: all edge functions of one sign (zeros on an edge allowed).
    if ((u < 0 || v < 0 || w < 0) && (u > 0 || v > 0 || w > 0)) return false;
    const float det = u + v + w;
    if (det == 0 || !std::isfinite(det)) return false;
    const float az = ray.sz * A[ray.kz], bz = ray.sz * B[ray.kz], cz = ray.sz * C[ray.kz];
    const float inverse = 1 / det;
    const float t = (u * az + v * bz + w * cz) * inverse;
    // The range is checked on t itself (not, as the paper does to save the
    // division, on t * det): so a triangle is accepted exactly when its t
    // is in range, whatever t_max, and every traversal order agrees.
    if (!(t >= 0 && t <= t_max)) return false;
    hit.t = t;
    hit.u = u * inverse;
    hit.v = v * inverse;
    return true;
  }
};

}  // namespace kdtrace
