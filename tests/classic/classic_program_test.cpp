// The classic program as a user runs it: its figures on the course's teapot
// (when ../shared is present) and on the project's own, the k-d tree's image
// against brute force's, and its handling of bad input.

#include "classic_scene.h"
#include "support/run_command.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>

namespace classic_test {
namespace {

using test_support::CommandResult;
using test_support::runCommand;

const std::string kSourceDir = KDTRACE_SOURCE_DIR;
const std::string kClassicBinaries = CLASSIC_BINARY_DIR;
const std::string kOwnTeapot = kSourceDir + "/classic/teapot.obj";
const std::string kCourseTeapot = kSourceDir + "/../shared/scenes/course-teapot.obj";

struct ClassicRun {
  CommandResult result;
  unsigned long long tests = 0, found = 0;
  std::string bmp;
};

unsigned long long figure(const std::string& text, const std::string& name) {
  std::smatch match;
  if (!std::regex_search(text, match, std::regex(name + ": ([0-9]+)"))) return 0;
  return std::stoull(match[1]);
}

// Each variant traces each scene once (256 x 256); the tests share the runs.
const ClassicRun& classicRun(const std::string& variant, const std::string& scene) {
  static std::map<std::string, ClassicRun> runs;
  std::string key = variant + " " + scene;
  auto found = runs.find(key);
  if (found != runs.end()) return found->second;
  static const std::string directory = test_support::makeTemporaryDirectory();
  ClassicRun run;
  run.bmp = directory + "/" + variant + "-" + std::to_string(runs.size()) + ".bmp";
  run.result = runCommand(kClassicBinaries + "/classic_" + variant + " --file '" + scene +
                              "' --no_ppm -o '" + run.bmp + "'",
                          directory);
  run.tests = figure(run.result.err, "ray/triangle intersection tests");
  run.found = figure(run.result.err, "ray/triangle intersections found");
  return runs[key] = run;
}

void requireCourseTeapot() {
  if (!test_support::fileExists(kCourseTeapot)) GTEST_SKIP() << kCourseTeapot << " is not present";
}

// Figures of the course's program on its teapot (SPEC.md). The counts of
// hits depend on the last bit of floating-point rounding (the compiler's
// use of fused multiply-add, for one); on this project's machines the
// brute-force test counts agree exactly and the counts found within 3.
void expectCourseFigures(const std::string& variant, double tests, double found,
                         double tests_tolerance, double found_tolerance) {
  requireCourseTeapot();
  const ClassicRun& run = classicRun(variant, kCourseTeapot);
  ASSERT_EQ(run.result.exit_code, 0) << run.result.err;
  EXPECT_NEAR(double(run.tests), tests, tests_tolerance) << run.result.err;
  EXPECT_NEAR(double(run.found), found, found_tolerance) << run.result.err;
}

TEST(ClassicFigures, CourseTeapotBruteForceOptimisedTest) {
  expectCourseFigures("bruteforce", 519950720, 35294, 519950720 * 1e-4, 5);
}

TEST(ClassicFigures, CourseTeapotBruteForcePlainTest) {
  expectCourseFigures("plain", 519950720, 38215, 519950720 * 1e-4, 5);
}

TEST(ClassicFigures, CourseTeapotKDTreeWithinOnePercent) {
  expectCourseFigures("kdtree", 139090305, 36806, 139090305 * 0.01, 36806 * 0.01);
}

// The same figures on the project's teapot, as measured when the project's
// teapot was committed.
TEST(ClassicFigures, OwnTeapot) {
  const ClassicRun& brute = classicRun("bruteforce", kOwnTeapot);
  const ClassicRun& plain = classicRun("plain", kOwnTeapot);
  const ClassicRun& tree = classicRun("kdtree", kOwnTeapot);
  for (const ClassicRun* run : {&brute, &plain, &tree}) ASSERT_EQ(run->result.exit_code, 0) << run->result.err;
  // Primary rays test all 65,536 x 6,320 triangles, shadow rays fewer.
  EXPECT_GT(brute.tests, 65536ull * 6320);
  EXPECT_EQ(brute.tests, plain.tests);
  EXPECT_NEAR(double(brute.tests), 519774794.0, 519774794.0 * 1e-4);
  EXPECT_NEAR(double(brute.found), 19534.0, 5.0);
  EXPECT_NEAR(double(plain.found), 38218.0, 5.0);
  EXPECT_NEAR(double(tree.tests), 138919508.0, 138919508.0 * 0.01);
  EXPECT_NEAR(double(tree.found), 35541.0, 35541.0 * 0.01);
}

// --- The k-d tree's image against brute force's ---------------------------

struct Bitmap {
  int width = 0, height = 0;
  std::string pixels;  // BGR rows as stored
};

Bitmap readBmp(const std::string& path) {
  std::string data = test_support::readFile(path);
  Bitmap bmp;
  if (data.size() < 54 || data.compare(0, 2, "BM") != 0) return bmp;
  auto word = [&](std::size_t at) {
    return int(std::uint8_t(data[at])) | int(std::uint8_t(data[at + 1])) << 8 |
           int(std::uint8_t(data[at + 2])) << 16 | int(std::uint8_t(data[at + 3])) << 24;
  };
  bmp.width = word(18);
  bmp.height = word(22);
  bmp.pixels = data.substr(54);
  return bmp;
}

// Pixels (x, y from the top) whose colours differ between two images.
std::set<std::pair<int, int>> differingPixels(const Bitmap& a, const Bitmap& b) {
  std::set<std::pair<int, int>> pixels;
  int row = (a.width * 3 + 3) & ~3;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      if (a.pixels.compare(std::size_t(y) * row + x * 3, 3, b.pixels, std::size_t(y) * row + x * 3, 3) != 0)
        pixels.insert({x, a.height - 1 - y});
  return pixels;
}

// Brute force and the tree find the same triangle at the same t for every
// pixel (classic_kdtree_test checks this); the images still differ where
// g++ fused multiply-adds differently in the two builds, by one level of
// one channel at a handful of pixels. Built without fusion they are equal.
void expectSameImage(const std::string& scene) {
  const ClassicRun& brute = classicRun("bruteforce_unfused", scene);
  const ClassicRun& tree = classicRun("kdtree_unfused", scene);
  Bitmap a = readBmp(brute.bmp), b = readBmp(tree.bmp);
  ASSERT_EQ(a.width, 256) << brute.result.err;
  EXPECT_EQ(a.pixels, b.pixels) << differingPixels(a, b).size() << " pixels differ";
}

void expectSameImageUpToRounding(const std::string& scene) {
  const ClassicRun& brute = classicRun("bruteforce", scene);
  const ClassicRun& tree = classicRun("kdtree", scene);
  Bitmap a = readBmp(brute.bmp), b = readBmp(tree.bmp);
  ASSERT_EQ(a.width, 256) << brute.result.err;
  EXPECT_LE(differingPixels(a, b).size(), 5u);
  for (std::size_t i = 0; i < a.pixels.size(); ++i)
    EXPECT_LE(std::abs(int(std::uint8_t(a.pixels[i])) - int(std::uint8_t(b.pixels[i]))), 1) << "byte " << i;
}

TEST(ClassicImages, KDTreeImageEqualsBruteForceOnTheCourseTeapot) {
  requireCourseTeapot();
  expectSameImage(kCourseTeapot);
  expectSameImageUpToRounding(kCourseTeapot);
}

TEST(ClassicImages, KDTreeImageEqualsBruteForceOnTheOwnTeapot) {
  expectSameImage(kOwnTeapot);
  expectSameImageUpToRounding(kOwnTeapot);
}

// --- Output and options ----------------------------------------------------

TEST(ClassicProgram, WritesAPpmToStandardOutputByDefault) {
  std::string directory = test_support::makeTemporaryDirectory();
  CommandResult result = runCommand(kClassicBinaries + "/classic_kdtree --file '" + kOwnTeapot +
                                        "' --width 40 --height 30", directory);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.out.substr(0, 13), "P6\n40 30\n255\n");
  EXPECT_EQ(result.out.size(), 13 + 40 * 30 * 3u);
  Bitmap bmp = readBmp(directory + "/output.bmp");
  EXPECT_EQ(bmp.width, 40);
  EXPECT_EQ(bmp.height, 30);
  EXPECT_NE(result.err.find("read 6320 triangles, 3241 vertices and 3241 normals"), std::string::npos);
  EXPECT_NE(result.err.find("FLOAT: float (4 bytes)"), std::string::npos);
}

TEST(ClassicProgram, ReadsTeapotObjInTheCurrentFolderByDefault) {
  std::string directory = test_support::makeTemporaryDirectory();
  CommandResult result =
      runCommand("cp '" + kOwnTeapot + "' teapot.obj && " + kClassicBinaries +
                     "/classic_kdtree --no_ppm --width 16 --height 16 -o small.bmp", directory);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_TRUE(result.out.empty());
  EXPECT_TRUE(test_support::fileExists(directory + "/small.bmp"));
}

TEST(ClassicProgram, ReversedFacesGiveTheSameImage) {
  std::string directory = test_support::makeTemporaryDirectory();
  std::string program = kClassicBinaries + "/classic_kdtree --file '" + kOwnTeapot + "' --no_ppm ";
  ASSERT_EQ(runCommand(program + "-o a.bmp", directory).exit_code, 0);
  ASSERT_EQ(runCommand(program + "-r -o b.bmp", directory).exit_code, 0);
  // The tests are two-sided: only rounding at edges may differ.
  EXPECT_LE(differingPixels(readBmp(directory + "/a.bmp"), readBmp(directory + "/b.bmp")).size(), 20u);
}

TEST(ClassicProgram, HelpDescribesEveryOption) {
  CommandResult result = runCommand(kClassicBinaries + "/classic_bruteforce --help");
  EXPECT_EQ(result.exit_code, 0);
  for (const char* option : {"--file", "--width", "--height", "--no_ppm", "-o", "-r", "--help"})
    EXPECT_NE(result.out.find(option), std::string::npos) << option;
}

// --- Bad input: one line on stderr, a non-zero exit, no output file --------

struct BadInput {
  const char* name;
  const char* obj;        // the scene's content, or nullptr for no file
  const char* arguments;  // after --file scene.obj
  const char* message;    // the expected line on stderr (a regular expression)
};

const BadInput kBadInputs[] = {
    {"missing file", nullptr, "", "raytracer: scene.obj: cannot open file for reading"},
    {"index out of range", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "",
     "raytracer: scene.obj:4: vertex index 4 is out of range \\(1..3\\)"},
    {"index zero", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "",
     "raytracer: scene.obj:4: vertex index 0 is out of range \\(1..3\\)"},
    {"normal index out of range", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//2\n", "",
     "raytracer: scene.obj:5: normal index 2 is out of range \\(1..1\\)"},
    {"malformed number", "v 0 0 0\nv 1 0.5.1 0\nv 0 1 0\nf 1 2 3\n", "",
     "raytracer: scene.obj:2: malformed number '0.5.1'"},
    {"missing coordinate", "v 0 0\n", "", "raytracer: scene.obj:1: expected three coordinates"},
    {"malformed index", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2x 3\n", "",
     "raytracer: scene.obj:4: malformed vertex index '2x'"},
    {"quad", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 4 3\n", "",
     "raytracer: scene.obj:5: face with 4 vertices \\(only triangles are supported\\)"},
    {"empty scene", "# nothing\nv 0 0 0\n", "", "raytracer: scene.obj: no triangles"},
    {"width not a number", "", "--width abc", "raytracer: --width needs a positive whole number, not 'abc'"},
    {"width zero", "", "--width 0", "raytracer: --width needs a positive whole number, not '0'"},
    {"height negative", "", "--height -3", "raytracer: --height needs a positive whole number, not '-3'"},
    {"height absurd", "", "--height 99999999999999999999", "raytracer: --height needs a positive whole number, not '9+'"},
    {"width absurd", "", "--width 100000", "raytracer: --width 100000 is too large \\(at most 16384\\)"},
    {"missing value", "", "--width", "raytracer: --width needs a value"},
    {"unknown option", "", "--fast", "raytracer: unknown option '--fast' \\(try --help\\)"},
};

void PrintTo(const BadInput& input, std::ostream* out) { *out << input.name; }

class ClassicBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(ClassicBadInput, FailsWithOneClearLine) {
  const BadInput& input = GetParam();
  std::string directory = test_support::makeTemporaryDirectory();
  if (input.obj != nullptr) {
    std::ofstream(directory + "/scene.obj") << input.obj;
  } else {
    std::filesystem::remove(directory + "/scene.obj");
  }
  // A valid scene for the option errors.
  if (input.obj != nullptr && input.obj[0] == '\0')
    std::ofstream(directory + "/scene.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  CommandResult result = runCommand(
      kClassicBinaries + "/classic_bruteforce --file scene.obj " + input.arguments, directory);
  EXPECT_NE(result.exit_code, 0);
  EXPECT_TRUE(result.out.empty());
  EXPECT_TRUE(std::regex_match(result.err, std::regex(std::string(input.message) + "\n")))
      << "stderr: " << result.err;
  EXPECT_FALSE(test_support::fileExists(directory + "/output.bmp"));
  EXPECT_FALSE(test_support::fileExists(directory + "/output.bmp.part"));
}

INSTANTIATE_TEST_SUITE_P(AllCases, ClassicBadInput, ::testing::ValuesIn(kBadInputs),
                         [](const ::testing::TestParamInfo<BadInput>& info) {
                           std::string name = info.param.name;
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

TEST(ClassicProgram, UnwritableOutputLeavesNoFile) {
  std::string directory = test_support::makeTemporaryDirectory();
  CommandResult result = runCommand(kClassicBinaries + "/classic_kdtree --file '" + kOwnTeapot +
                                        "' --width 8 --height 8 --no_ppm -o missing/dir/out.bmp",
                                    directory);
  EXPECT_NE(result.exit_code, 0);
  EXPECT_NE(result.err.find("missing/dir/out.bmp: cannot write file"), std::string::npos) << result.err;
}

TEST(ClassicProgram, ADirectoryAsSceneIsAClearError) {
  std::string directory = test_support::makeTemporaryDirectory();
  CommandResult result = runCommand(kClassicBinaries + "/classic_bruteforce --file . --no_ppm", directory);
  EXPECT_NE(result.exit_code, 0);
  EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
  EXPECT_FALSE(test_support::fileExists(directory + "/output.bmp"));
}

}  // namespace
}  // namespace classic_test
