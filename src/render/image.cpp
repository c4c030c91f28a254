#include "render/image.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBI_WRITE_NO_STDIO_FOPEN_WARNINGS
#include <stb/stb_image_write.h>

namespace kdtrace {

void Image::set(int x, int y, const Vec3& colour) {
  std::size_t i = (static_cast<std::size_t>(y) * width_ + x) * 3;
  for (int c = 0; c < 3; ++c)
    rgb_[i + c] = static_cast<std::uint8_t>(std::clamp(colour[c], 0.0f, 1.0f) * 255 + 0.5f);
}

void writePng(const Image& image, const std::string& path) {
  std::string temporary = path + ".part";
  if (!stbi_write_png(temporary.c_str(), image.width(), image.height(), 3,
                      image.rgb().data(), image.width() * 3) ||
      std::rename(temporary.c_str(), path.c_str()) != 0) {
    std::remove(temporary.c_str());
    throw std::runtime_error(path + ": cannot write the PNG file");
  }
}

}  // namespace kdtrace
