#pragma once
// The subcommands of kdtrace, each in a file of its own.

#include <CLI/CLI.hpp>

#include <functional>

namespace kdtrace {

// Each command registers its options and the action to run once parsed.
void addTeapotCommand(CLI::App& app);
void addRenderCommand(CLI::App& app);
void addBenchCommand(CLI::App& app);

// Runs the action of the subcommand that was given.
void runSelectedCommand(CLI::App& app);

// Registers the action of a subcommand, run by runSelectedCommand.
void setAction(CLI::App* command, std::function<void()> action);

}  // namespace kdtrace
