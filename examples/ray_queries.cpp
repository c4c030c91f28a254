// Ray queries through the engine from a program of one's own: a mesh (a
// scene file, or the built-in teapot), the bench's quickest k-d tree over
// it, and for a grid of rays from a point outside the mesh each ray's
// nearest hit and whether the way from it to a light is clear. On meshes
// of up to 200,000 triangles the same rays go through brute force too
// (which tests every triangle), whose answers every tree gives exactly.
// Built with the project: build/ray_queries [SCENE].
//
// In a CMake project of one's own: add_subdirectory(kdtrace) and
// target_link_libraries(your_program PRIVATE kdtrace_engine).

#include "accel/brute_force.h"
#include "accel/kd/kd_accelerator.h"
#include "accel/kd/kd_builder.h"
#include "scene/scene_loader.h"
#include "scene/teapot.h"

#include <cstdio>
#include <exception>
#include <limits>

using namespace kdtrace;

// What a grid of rays found: hits, lit hits, and the sum of the hit
// triangles' indices (equal sums: the same triangles, as a rule).
struct Answers {
  int hits = 0, lit = 0;
  unsigned long long triangles = 0;
};

// An n x n grid of rays from eye through the box's middle plane facing it,
// each with one shadow ray to the light. Any accelerator will do: a tree
// and brute force have the same queries. Each thread needs a context of
// its own (its traversal stack, and for some trees a mailbox).
template <typename Accelerator>
Answers traceGrid(const Accelerator& accelerator, const Bounds3& box, int n) {
  auto context = accelerator.template makeContext<false>();
  const Vec3 size = box.extent(), middle = box.lo + size * 0.5f;
  const Vec3 eye = middle + Vec3(0, 0, 2 * length(size)), light = eye + Vec3(size.x, size.y, 0);
  Answers answers;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const Vec3 target = box.lo + Vec3(size.x * (i + 0.5f) / n, size.y * (j + 0.5f) / n, size.z * 0.5f);
      const Ray ray{eye, target - eye};  // the direction need not be of unit length
      Hit hit;
      if (!accelerator.template nearestHit<MollerTrumboreTest>(ray, std::numeric_limits<float>::infinity(), hit,
                                                               context))
        continue;
      ++answers.hits;
      answers.triangles += hit.triangle;
      // From a hair in front of the surface to the light: anything at
      // 0 <= t <= 1 is in the way.
      const Vec3 point = ray.at(hit.t * 0.9999f);
      answers.lit += !accelerator.template occluded<MollerTrumboreTest>(Ray{point, light - point}, 1.0f, context);
    }
  }
  return answers;
}

int main(int argc, char** argv) {
  try {
    const Mesh mesh = argc > 1 ? loadMesh(argv[1]) : makeTeapot();
    // Accelerators refer to the soup: it must outlive them.
    const TriangleSoup soup(mesh);
    Bounds3 box;
    for (std::size_t i = 0; i < soup.size(); ++i) box.extend(soup.bounds(i));
    // quickestOptions: the bench's tree, whose leaves are blocks for
    // Möller and Trumbore's test; its costs depend on the scene's size.
    const KdAccelerator tree(soup, buildKdTree(soup, quickestOptions(soup.size())));
    const int n = 128;
    const Answers by_tree = traceGrid(tree, box, n);
    std::printf("%zu triangles, tree built in %.3f s, %d rays\n", soup.size(), tree.tree().build_seconds, n * n);
    std::printf("k-d tree:    %d hits, %d lit, triangle sum %llu\n", by_tree.hits, by_tree.lit, by_tree.triangles);
    if (soup.size() > 200000) return 0;
    const Answers by_brute_force = traceGrid(BruteForce(soup), box, n);
    std::printf("brute force: %d hits, %d lit, triangle sum %llu\n", by_brute_force.hits, by_brute_force.lit,
                by_brute_force.triangles);
    const bool same = by_tree.hits == by_brute_force.hits && by_tree.lit == by_brute_force.lit &&
                      by_tree.triangles == by_brute_force.triangles;
    std::printf("%s\n", same ? "the same answers" : "different answers");
    return same ? 0 : 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "ray_queries: %s\n", error.what());
    return 1;
  }
}
