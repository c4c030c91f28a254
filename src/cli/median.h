#pragma once
// The median of timings: the figure the commands report, robust against
// the odd run the shared machine slows down.

#include <algorithm>
#include <vector>

namespace kdtrace {

inline double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : (values[n / 2 - 1] + values[n / 2]) / 2;
}

}  // namespace kdtrace
