#pragma once
// A false-colour picture of per-pixel work (intersection tests or traversal
// steps), with its scale drawn beneath: a colour bar from 0 to the largest
// value, labelled at both ends.

#include "render/image.h"

#include <cstdint>
#include <vector>

namespace kdtrace {

// values: width x height, row by row. The image is 14 rows taller than the
// render, for the scale.
Image heatmapImage(const std::vector<std::uint32_t>& values, int width, int height);

}  // namespace kdtrace
