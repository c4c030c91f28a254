#pragma once
// The course's lighting: one white point light, one material, ambient plus
// diffuse with hard shadows and normals interpolated from the vertices.

#include "geometry/bounds3.h"
#include "render/camera.h"
#include "scene/mesh.h"

#include <algorithm>

namespace kdtrace {

struct CourseLighting {
  Vec3 light{500, 500, 1000};
  Vec3 material{1.0f, 0.7f, 0.8f};
  float ambient = 0.3f;
  float diffuse = 0.7f;

  // The course's light for other scenes: placed as the course's stands to
  // its teapot, above, to the right of and behind the camera, about 350
  // scene radii away.
  static CourseLighting relativeTo(const Camera& camera, const Bounds3& scene) {
    CourseLighting lighting;
    const Vec3 centre = (scene.lo + scene.hi) * 0.5f;
    const float radius = std::max(length(scene.extent()) * 0.5f, 1e-6f);
    const Vec3 towards = normalize(camera.rightDirection() * 0.45f + camera.upDirection() * 0.45f -
                                   camera.viewDirection() * 0.8f);
    lighting.light = centre + towards * (350 * radius);
    return lighting;
  }

  // The shadow ray starts just before the hit, at 0.9999 t, as in the
  // course, and reaches the light at t = 1.
  Ray shadowRay(const Ray& primary, const Hit& hit) const {
    Vec3 origin = primary.at(0.9999f * hit.t);
    return {origin, light - origin};
  }

  Vec3 shade(const Mesh& mesh, const Ray& primary, const Hit& hit, bool in_shadow) const {
    float intensity = ambient;
    if (!in_shadow) {
      const auto& corners = mesh.triangles[hit.triangle];
      Vec3 normal = normalize(mesh.normals[corners[0]] * hit.u + mesh.normals[corners[1]] * hit.v +
                              mesh.normals[corners[2]] * (1 - hit.u - hit.v));
      float cosine = dot(normal, normalize(light - primary.at(hit.t)));
      intensity += diffuse * std::max(0.0f, cosine);
    }
    return material * intensity;
  }
};

}  // namespace kdtrace
