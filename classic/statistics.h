// The global statistics of one run: how many ray/triangle intersection
// tests were performed and how many of them reported a hit.
#ifndef CLASSIC_STATISTICS_H
#define CLASSIC_STATISTICS_H

#include <ostream>

class Statistics {
public:
  unsigned long long no_ray_triangle_intersection_tests;
  unsigned long long no_ray_triangle_intersections_found;

  Statistics();

  // Prints the figures in the course's layout, with the ray tracing time
  // (which includes building the k-d tree) and the precision in use.
  void print(std::ostream& out, double ray_tracing_seconds) const;
};

extern Statistics stats;

#endif
