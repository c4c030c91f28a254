// classic/teapot.obj is exactly what `kdtrace teapot` writes (N = 10).

#include "scene/obj_writer.h"
#include "scene/teapot.h"
#include "support/run_command.h"

#include <gtest/gtest.h>

#include <sstream>

namespace kdtrace {
namespace {

TEST(CommittedTeapot, EqualsTheGeneratorsOutput) {
  std::ostringstream generated;
  writeObj(makeTeapot(10), generated);
  std::string committed = test_support::readFile(KDTRACE_SOURCE_DIR "/classic/teapot.obj");
  EXPECT_TRUE(committed == generated.str())
      << "classic/teapot.obj is stale: run build/kdtrace teapot -o classic/teapot.obj";
}

TEST(CommittedTeapot, KdtraceTeapotCommandWritesIt) {
  std::string directory = test_support::makeTemporaryDirectory();
  auto result = test_support::runCommand(KDTRACE_BINARY " teapot -o out.obj", directory);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_TRUE(test_support::readFile(directory + "/out.obj") ==
              test_support::readFile(KDTRACE_SOURCE_DIR "/classic/teapot.obj"));
  auto finer = test_support::runCommand(KDTRACE_BINARY " teapot --tess 20", directory);
  ASSERT_EQ(finer.exit_code, 0) << finer.err;
  EXPECT_EQ(finer.out.rfind("# 25440 triangles", 0), 0u);  // 64 * 400 - 8 * 20
  auto bad = test_support::runCommand(KDTRACE_BINARY " teapot --tess 0", directory);
  EXPECT_NE(bad.exit_code, 0);
}

}  // namespace
}  // namespace kdtrace
