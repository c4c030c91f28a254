#include "render/heatmap.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

namespace kdtrace {
namespace {

// Black, blue, magenta, orange, yellow, white: dark for little work, bright
// for much, readable without colour vision too.
Vec3 falseColour(float x) {
  static const std::array<Vec3, 6> stops = {Vec3(0, 0, 0),     Vec3(0.1f, 0.1f, 0.6f), Vec3(0.7f, 0.1f, 0.6f),
                                            Vec3(1, 0.45f, 0.1f), Vec3(1, 0.9f, 0.2f), Vec3(1, 1, 1)};
  float scaled = std::clamp(x, 0.0f, 1.0f) * (stops.size() - 1);
  std::size_t i = std::min(static_cast<std::size_t>(scaled), stops.size() - 2);
  float f = scaled - static_cast<float>(i);
  return stops[i] * (1 - f) + stops[i + 1] * f;
}

// Digits in a 3 x 5 pixel font, one row per 3 bits.
const std::array<std::array<std::uint8_t, 5>, 10> kDigits = {{
    {7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7}, {7, 1, 7, 1, 7}, {5, 5, 7, 1, 1},
    {7, 4, 7, 1, 7}, {7, 4, 7, 5, 7}, {7, 1, 1, 1, 1}, {7, 5, 7, 5, 7}, {7, 5, 7, 1, 7},
}};

void drawNumber(Image& image, std::uint32_t value, int x, int y, bool align_right) {
  std::string digits = std::to_string(value);
  int width = static_cast<int>(digits.size()) * 4 - 1;
  if (align_right) x -= width;
  for (char digit : digits) {
    for (int row = 0; row < 5; ++row)
      for (int column = 0; column < 3; ++column)
        if ((kDigits[digit - '0'][row] >> (2 - column)) & 1) {
          int px = x + column, py = y + row;
          if (px >= 0 && px < image.width() && py >= 0 && py < image.height()) image.setBytes(px, py, 255, 255, 255);
        }
    x += 4;
  }
}

}  // namespace

Image heatmapImage(const std::vector<std::uint32_t>& values, int width, int height) {
  constexpr int kScaleRows = 14;
  const std::uint32_t largest = std::max<std::uint32_t>(1, *std::max_element(values.begin(), values.end()));
  Image image(width, height + kScaleRows);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      image.set(x, y, falseColour(float(values[std::size_t(y) * width + x]) / float(largest)));
  for (int x = 0; x < width; ++x)
    for (int y = height + 1; y < height + 6; ++y) image.set(x, y, falseColour(float(x) / std::max(1, width - 1)));
  drawNumber(image, 0, 1, height + 8, false);
  drawNumber(image, largest, width - 1, height + 8, true);
  return image;
}

}  // namespace kdtrace
