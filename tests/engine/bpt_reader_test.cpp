#include "scene/bpt_reader.h"
#include "scene/teapot.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace kdtrace {
namespace {

std::string patchText(int count) {
  std::string text = std::to_string(count) + "\n";
  for (int p = 0; p < count; ++p) {
    text += "3 3\n";
    for (int i = 0; i < 16; ++i) text += std::to_string(i) + " " + std::to_string(p) + " 0.5\n";
  }
  return text;
}

std::string errorOf(const std::string& text) {
  try {
    readBezierPatches(text, "test.bpt");
  } catch (const std::runtime_error& error) {
    return error.what();
  }
  return "no error";
}

TEST(BptReader, ReadsControlPointsRowByRow) {
  auto patches = readBezierPatches(patchText(2), "test.bpt");
  ASSERT_EQ(patches.size(), 2u);
  EXPECT_EQ(patches[1].control[1][2].x, 6.0f);
  EXPECT_EQ(patches[1].control[1][2].y, 1.0f);
  EXPECT_EQ(patches[1].control[3][3].z, 0.5f);
}

TEST(BptReader, NewellTeapotHas32Patches) {
  // Through the embedded copy of data/newell-teapot.bpt.
  EXPECT_EQ(newellTeapotPatches().size(), 32u);
}

TEST(BptReader, NamesFileAndLineOfAMalformedCoordinate) {
  std::string text = patchText(1);
  text.replace(text.find("0.5"), 3, "0.x");
  EXPECT_EQ(errorOf(text), "test.bpt:3: malformed coordinate '0.x'");
}

TEST(BptReader, RejectsNonBicubicPatches) {
  EXPECT_EQ(errorOf("1\n2 3\n"), "test.bpt:2: only bicubic patches (3 3) are supported");
}

TEST(BptReader, RejectsATruncatedFile) {
  std::string text = patchText(2);
  text.resize(text.size() / 2);
  EXPECT_NE(errorOf(text).find("found the end of the file"), std::string::npos);
}

TEST(BptReader, RejectsABadCount) {
  EXPECT_EQ(errorOf("zero\n"), "test.bpt:1: expected the number of patches, found 'zero'");
  EXPECT_EQ(errorOf("-4\n"), "test.bpt:1: implausible patch count -4");
}

}  // namespace
}  // namespace kdtrace
