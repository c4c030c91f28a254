#include "cli/commands.h"

#include <map>

namespace kdtrace {
namespace {

std::map<const CLI::App*, std::function<void()>>& actions() {
  static std::map<const CLI::App*, std::function<void()>> registered;
  return registered;
}

}  // namespace

void setAction(CLI::App* command, std::function<void()> action) {
  actions()[command] = std::move(action);
}

void runSelectedCommand(CLI::App& app) {
  for (const CLI::App* command : app.get_subcommands()) actions().at(command)();
}

}  // namespace kdtrace
