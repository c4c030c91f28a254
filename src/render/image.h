#pragma once
// An 8-bit RGB image, rows from the top, and its files.

#include "geometry/vec3.h"

#include <cstdint>
#include <string>
#include <vector>

namespace kdtrace {

class Image {
public:
  Image(int width, int height)
      : width_(width), height_(height),
        rgb_(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3) {}

  int width() const { return width_; }
  int height() const { return height_; }
  const std::vector<std::uint8_t>& rgb() const { return rgb_; }

  // Stores a colour with channels in [0, 1] (clamped), rounded to 8 bits.
  void set(int x, int y, const Vec3& colour);
  void setBytes(int x, int y, std::uint8_t r, std::uint8_t g, std::uint8_t b);

private:
  int width_, height_;
  std::vector<std::uint8_t> rgb_;
};

// Throws std::runtime_error unless the path ends in .png, .ppm or .bmp.
void checkImagePath(const std::string& path);

// Writes the image as PNG, PPM (binary) or BMP, chosen by the path's
// extension, through a temporary file so that a failure never leaves a
// half-written file; throws std::runtime_error naming the path.
void writeImage(const Image& image, const std::string& path);

}  // namespace kdtrace
