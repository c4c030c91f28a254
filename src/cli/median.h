#pragma once
// The median of timings: the figure the commands report, robust against
// the odd run the shared machine slows down; with it the least and the
// most, which show the spread. None of an empty set.

#include <algorithm>
#include <vector>

namespace kdtrace {

inline double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : (values[n / 2 - 1] + values[n / 2]) / 2;
}

inline double least(const std::vector<double>& values) { return *std::min_element(values.begin(), values.end()); }

inline double most(const std::vector<double>& values) { return *std::max_element(values.begin(), values.end()); }

}  // namespace kdtrace
