#include "statistics.h"

#include "math.h"

#include <iomanip>

// Spells the FLOAT macro's value, e.g. "float" or "double".
#define CLASSIC_STRINGIFY_VALUE(x) #x
#define CLASSIC_STRINGIFY(x) CLASSIC_STRINGIFY_VALUE(x)

Statistics stats;

Statistics::Statistics()
    : no_ray_triangle_intersection_tests(0),
      no_ray_triangle_intersections_found(0) {}

void Statistics::print(std::ostream& out, double ray_tracing_seconds) const {
  out << "FLOAT: " << CLASSIC_STRINGIFY(FLOAT) << " (" << sizeof(FLOAT)
      << " bytes)\n"
      << "ray tracing time: " << std::fixed << std::setprecision(3)
      << ray_tracing_seconds << " s\n"
      << "ray/triangle intersection tests: "
      << no_ray_triangle_intersection_tests << "\n"
      << "ray/triangle intersections found: "
      << no_ray_triangle_intersections_found << "\n";
}
