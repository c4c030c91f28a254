// kdtrace teapot [--tess N] [-o FILE]: writes the tessellated Utah teapot.

#include "cli/commands.h"
#include "cli/output_file.h"
#include "scene/obj_writer.h"
#include "scene/teapot.h"

#include <iostream>
#include <memory>
#include <sstream>

namespace kdtrace {

void addTeapotCommand(CLI::App& app) {
  struct Options {
    int tessellation = kCourseTessellation;
    std::string output;
  };
  auto options = std::make_shared<Options>();
  CLI::App* command = app.add_subcommand(
      "teapot", "Write the Utah teapot, tessellated from Newell's patches, as OBJ");
  command->add_option("--tess", options->tessellation, "quads per patch side (N x N per patch)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  command->add_option("-o,--output", options->output, "OBJ file to write (default: standard output)");
  setAction(command, [options] {
    std::ostringstream obj;
    writeObj(makeTeapot(options->tessellation), obj);
    if (options->output.empty()) {
      std::cout << obj.str();
    } else {
      writeFileAtomically(options->output, obj.str());
    }
  });
}

}  // namespace kdtrace
