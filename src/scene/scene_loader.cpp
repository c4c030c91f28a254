#include "scene/scene_loader.h"

#include <algorithm>
#include <cctype>
#include <stdexcept>

namespace kdtrace {

Mesh loadMesh(const std::string& path) {
  std::string lower = path;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  auto endsWith = [&](const std::string& suffix) {
    return lower.size() >= suffix.size() && lower.compare(lower.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  if (endsWith(".obj")) return loadObj(path);
  if (endsWith(".ply") || endsWith(".ply.gz")) return loadPly(path);
  throw std::runtime_error(path + ": unknown scene format (expected .obj, .ply or .ply.gz)");
}

}  // namespace kdtrace
