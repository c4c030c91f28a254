#pragma once
// Reads Bézier patches in the .bpt text format: the number of patches, then
// for each patch its degrees ("3 3": bicubic) and 16 control points x y z,
// row by row.

#include "scene/bezier_patch.h"

#include <string>
#include <string_view>
#include <vector>

namespace kdtrace {

// Throws std::runtime_error "NAME:LINE: problem" on malformed input.
std::vector<BezierPatch> readBezierPatches(std::string_view text,
                                           const std::string& name);

}  // namespace kdtrace
