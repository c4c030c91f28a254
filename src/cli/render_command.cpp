// kdtrace render: renders the built-in teapot with the course's camera and
// lighting and prints the statistics of the trace.

#include "accel/brute_force.h"
#include "cli/commands.h"
#include "cli/statistics_table.h"
#include "render/renderer.h"
#include "scene/teapot.h"

#include <chrono>
#include <iostream>
#include <memory>

namespace kdtrace {

void addRenderCommand(CLI::App& app) {
  struct Options {
    int width = 256;
    int height = 256;
    std::string output = "kdtrace.png";
  };
  auto options = std::make_shared<Options>();
  CLI::App* command = app.add_subcommand(
      "render", "Render the built-in teapot (course camera) and print statistics");
  command->add_option("--width", options->width, "image width in pixels")
      ->check(CLI::Range(1, 16384))
      ->capture_default_str();
  command->add_option("--height", options->height, "image height in pixels")
      ->check(CLI::Range(1, 16384))
      ->capture_default_str();
  command->add_option("-o,--out", options->output, "PNG image to write")->capture_default_str();
  setAction(command, [options] {
    Mesh mesh = makeTeapot();
    BruteForce accelerator(mesh);
    RenderStatistics statistics;
    auto start = std::chrono::steady_clock::now();
    Image image = render(mesh, accelerator, options->width, options->height, statistics);
    statistics.trace_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    writePng(image, options->output);
    StatisticsTable table;
    table.add("scene", "built-in teapot, N = 10");
    table.add("triangles", mesh.triangles.size());
    table.add("image", std::to_string(options->width) + " x " + std::to_string(options->height) +
                           " -> " + options->output);
    table.add("accelerator", "brute");
    addRenderStatistics(table, statistics);
    table.print(std::cerr);
  });
}

}  // namespace kdtrace
