// kdtrace: the command line of the k-d tree ray tracing engine.

#include "cli/commands.h"

#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"kdtrace: a k-d tree ray tracer"};
  app.require_subcommand(1);
  // Usage errors in one line, like every other error of the command.
  app.failure_message([](const CLI::App*, const CLI::Error& error) {
    return std::string("kdtrace: ") + error.what() + " (try --help)\n";
  });
  kdtrace::addTeapotCommand(app);
  kdtrace::addRenderCommand(app);
  kdtrace::addBenchCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    return app.exit(error);
  }
  try {
    kdtrace::runSelectedCommand(app);
  } catch (const std::exception& error) {
    std::cerr << "kdtrace: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
