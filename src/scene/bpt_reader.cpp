#include "scene/bpt_reader.h"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace kdtrace {
namespace {

// Hands out whitespace-separated tokens, keeping count of lines for errors.
class Tokenizer {
public:
  Tokenizer(std::string_view text, const std::string& name)
      : text_(text), name_(name) {}

  [[noreturn]] void fail(const std::string& problem) const {
    throw std::runtime_error(name_ + ":" + std::to_string(line_) + ": " +
                             problem);
  }

  std::string_view next(const char* expected) {
    while (position_ < text_.size() && std::isspace(static_cast<unsigned char>(
                                           text_[position_]))) {
      if (text_[position_] == '\n') ++line_;
      ++position_;
    }
    if (position_ == text_.size()) fail(std::string("expected ") + expected +
                                        ", found the end of the file");
    std::size_t start = position_;
    while (position_ < text_.size() &&
           !std::isspace(static_cast<unsigned char>(text_[position_])))
      ++position_;
    return text_.substr(start, position_ - start);
  }

  long nextInteger(const char* expected) {
    std::string_view token = next(expected);
    long value = 0;
    auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (error != std::errc() || end != token.data() + token.size())
      fail(std::string("expected ") + expected + ", found '" + std::string(token) + "'");
    return value;
  }

  float nextCoordinate() {
    std::string_view token = next("a coordinate");
    std::string copy(token);
    char* end = nullptr;
    float value = std::strtof(copy.c_str(), &end);
    if (end != copy.c_str() + copy.size() || !std::isfinite(value))
      fail("malformed coordinate '" + copy + "'");
    return value;
  }

private:
  std::string_view text_;
  std::string name_;
  std::size_t position_ = 0;
  int line_ = 1;
};

}  // namespace

std::vector<BezierPatch> readBezierPatches(std::string_view text,
                                           const std::string& name) {
  Tokenizer tokens(text, name);
  long count = tokens.nextInteger("the number of patches");
  if (count <= 0 || count > 1000000) tokens.fail("implausible patch count " + std::to_string(count));
  std::vector<BezierPatch> patches(static_cast<std::size_t>(count));
  for (BezierPatch& patch : patches) {
    long degree_u = tokens.nextInteger("the patch's degree in u");
    long degree_v = tokens.nextInteger("the patch's degree in v");
    if (degree_u != 3 || degree_v != 3)
      tokens.fail("only bicubic patches (3 3) are supported");
    for (auto& row : patch.control)
      for (Vec3& point : row)
        for (int axis = 0; axis < 3; ++axis) point[axis] = tokens.nextCoordinate();
  }
  return patches;
}

}  // namespace kdtrace
