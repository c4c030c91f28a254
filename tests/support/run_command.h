#pragma once
// Runs a shell command for the tests, capturing its exit code and output.

#include <string>

namespace test_support {

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// Runs command with /bin/sh in directory (created if missing).
CommandResult runCommand(const std::string& command, const std::string& directory = ".");

std::string readFile(const std::string& path);
bool fileExists(const std::string& path);

// A fresh, empty directory under the system's temporary directory.
std::string makeTemporaryDirectory();

}  // namespace test_support
