#include "support/run_command.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

namespace test_support {

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream content;
  content << in.rdbuf();
  return content.str();
}

bool fileExists(const std::string& path) { return std::filesystem::exists(path); }

std::string makeTemporaryDirectory() {
  std::string pattern = (std::filesystem::temp_directory_path() / "kdtrace-test-XXXXXX").string();
  char* made = mkdtemp(pattern.data());
  return made ? std::string(made) : std::string();
}

CommandResult runCommand(const std::string& command, const std::string& directory) {
  std::filesystem::create_directories(directory);
  std::string out = directory + "/.stdout", err = directory + "/.stderr";
  std::string line = "cd '" + directory + "' && (" + command + ") >'" + out + "' 2>'" + err + "' </dev/null";
  CommandResult result;
  int status = std::system(line.c_str());
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = readFile(out);
  result.err = readFile(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return result;
}

}  // namespace test_support
