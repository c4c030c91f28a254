#pragma once
// A two-column table of named figures, printed aligned.

#include "render/renderer.h"

#include <cstdint>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace kdtrace {

class StatisticsTable {
public:
  void add(const std::string& name, const std::string& value) { rows_.emplace_back(name, value); }
  // Integers are printed with thousands separators.
  void add(const std::string& name, std::uint64_t value);
  void print(std::ostream& out) const;

private:
  std::vector<std::pair<std::string, std::string>> rows_;
};

void addRenderStatistics(StatisticsTable& table, const RenderStatistics& statistics);

}  // namespace kdtrace
