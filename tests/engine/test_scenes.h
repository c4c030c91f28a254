#pragma once
// Scenes and rays for the engine's differential tests: the teapot and the
// degenerate cases that break careless trees.

#include "accel/kd/kd_options.h"
#include "accel/triangle_soup.h"

#include <random>
#include <string>
#include <vector>

namespace kdtrace::testing {

struct NamedScene {
  std::string name;
  TriangleSoup soup;
};

// The teapot, a random soup, a flat scene, many identical triangles, a
// scene around 1e6, a soup with zero-area and non-finite triangles, and a
// room of axis-aligned walls split into squares.
std::vector<NamedScene> differentialScenes();

// Rays for a scene: from outside its box towards it, from inside it, from
// points on axis-aligned planes through its triangles' corners (where splits
// lie), and with zero direction components.
std::vector<Ray> differentialRays(const TriangleSoup& soup, std::size_t count, unsigned seed);

// Every combination of split, straddle policy, bounds and traversal; the
// SAH with leaf size 1, the middle split with the assignment's 16.
std::vector<KdTreeOptions> allKdVariants();
std::string describe(const KdTreeOptions& options);

// The box of the soup's triangles with finite corners (the others stay out
// of every tree).
Bounds3 finiteBox(const TriangleSoup& soup);
Vec3 randomPoint(std::mt19937& random, const Bounds3& box);
Vec3 randomDirection(std::mt19937& random);

}  // namespace kdtrace::testing
