#include "render/image.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>

namespace kdtrace {
namespace {

enum class Format { png, ppm, bmp };

Format formatOf(const std::string& path) {
  std::string extension = path.substr(std::min(path.size(), path.rfind('.') + 1));
  std::transform(extension.begin(), extension.end(), extension.begin(), ::tolower);
  if (extension == "png") return Format::png;
  if (extension == "ppm") return Format::ppm;
  if (extension == "bmp") return Format::bmp;
  throw std::runtime_error(path + ": unknown image format (expected .png, .ppm or .bmp)");
}

bool writePpm(const Image& image, const std::string& path) {
  FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) return false;
  bool ok = std::fprintf(file, "P6\n%d %d\n255\n", image.width(), image.height()) > 0 &&
            std::fwrite(image.rgb().data(), 1, image.rgb().size(), file) == image.rgb().size();
  return std::fclose(file) == 0 && ok;
}

}  // namespace

void checkImagePath(const std::string& path) { formatOf(path); }

void Image::set(int x, int y, const Vec3& colour) {
  auto byte = [](float c) { return static_cast<std::uint8_t>(std::clamp(c, 0.0f, 1.0f) * 255 + 0.5f); };
  setBytes(x, y, byte(colour.x), byte(colour.y), byte(colour.z));
}

void Image::setBytes(int x, int y, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  std::size_t i = (static_cast<std::size_t>(y) * width_ + x) * 3;
  rgb_[i] = r;
  rgb_[i + 1] = g;
  rgb_[i + 2] = b;
}

void writeImage(const Image& image, const std::string& path) {
  Format format = formatOf(path);
  std::string temporary = path + ".part";
  bool written = false;
  switch (format) {
    case Format::png:
      written = stbi_write_png(temporary.c_str(), image.width(), image.height(), 3, image.rgb().data(),
                               image.width() * 3) != 0;
      break;
    case Format::bmp:
      written = stbi_write_bmp(temporary.c_str(), image.width(), image.height(), 3, image.rgb().data()) != 0;
      break;
    case Format::ppm: written = writePpm(image, temporary); break;
  }
  if (!written || std::rename(temporary.c_str(), path.c_str()) != 0) {
    std::remove(temporary.c_str());
    throw std::runtime_error(path + ": cannot write the image");
  }
}

}  // namespace kdtrace
