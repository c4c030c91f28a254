// kdtrace render [SCENE]: renders a scene through the chosen accelerator and
// prints the statistics of the trace.
//
// The figures come from one counted trace; the trace time from --repeat
// further traces compiled without counting (their median), so that the
// counting never distorts the time.

#include "accel/triangle_soup.h"
#include "cli/accelerator_options.h"
#include "cli/commands.h"
#include "cli/median.h"
#include "cli/output_file.h"
#include "cli/progress_bar.h"
#include "cli/statistics_table.h"
#include "render/heatmap.h"
#include "render/renderer.h"
#include "scene/scene_loader.h"
#include "scene/teapot.h"

#include <algorithm>
#include <iostream>
#include <memory>
#include <thread>

namespace kdtrace {
namespace {

struct RenderArguments {
  std::string scene;  // empty: the built-in teapot
  int tessellation = kCourseTessellation;
  int width = 256, height = 256;
  std::string camera;  // course or auto; empty: course for the built-in teapot
  std::string test = "optimized";
  std::string output = "kdtrace.png";
  std::string stats_json;
  int repeats = 1;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::string> heatmap;  // KIND FILE
  AcceleratorArguments accelerator;
};

TriangleTestKind testKind(const std::string& test) {
  for (TriangleTestKind kind : {TriangleTestKind::plain, TriangleTestKind::optimized, TriangleTestKind::watertight,
                                TriangleTestKind::moller_trumbore})
    if (name(kind) == test) return kind;
  return TriangleTestKind::optimized;
}

Bounds3 meshBounds(const Mesh& mesh) {
  Bounds3 box;
  for (const Vec3& p : mesh.positions)
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) box.extend(p);
  return box;
}

// The scene, its camera and its light, as the arguments choose them.
struct Stage {
  Mesh mesh;
  std::string camera_kind;
  Camera camera;
  CourseLighting lighting;
};

Stage stageScene(const RenderArguments& a) {
  const bool builtin = a.scene.empty();
  Mesh mesh = builtin ? makeTeapot(a.tessellation) : loadMesh(a.scene);
  const std::string kind = a.camera.empty() ? (builtin ? "course" : "auto") : a.camera;
  const Bounds3 box = meshBounds(mesh);
  if (kind == "course") return {std::move(mesh), kind, Camera::course(a.width, a.height), CourseLighting()};
  const Camera camera = Camera::framing(box, a.width, a.height);
  return {std::move(mesh), kind, camera, CourseLighting::relativeTo(camera, box)};
}

RenderReport reportOf(const RenderArguments& a, const Stage& stage) {
  RenderReport report;
  report.scene = a.scene.empty() ? "built-in teapot, N = " + std::to_string(a.tessellation) : a.scene;
  report.triangles = stage.mesh.triangles.size();
  report.width = a.width;
  report.height = a.height;
  report.camera = stage.camera_kind;
  report.test = a.test;
  report.accelerator = finishChoice(a.accelerator, stage.mesh.triangles.size());
  report.repeats = a.repeats;
  report.threads = a.threads;
  return report;
}

// The median time of the uncounted traces.
double timedTraces(const Stage& stage, const Accelerator& accelerator, RenderSettings settings, int repeats) {
  settings.counting = false;
  settings.heatmap = Heatmap::none;
  std::vector<double> times;
  for (int i = 0; i < repeats; ++i) {
    // Once a tile: far too rare to show in the time.
    ProgressBar progress("timing " + std::to_string(i + 1) + "/" + std::to_string(repeats));
    settings.progress = progress.callback();
    times.push_back(render(stage.mesh, accelerator, stage.camera, stage.lighting, settings).statistics.trace_seconds);
  }
  return median(times);
}

void run(const RenderArguments& a) {
  checkImagePath(a.output);
  if (!a.heatmap.empty()) checkImagePath(a.heatmap[1]);
  const Stage stage = stageScene(a);
  RenderReport report = reportOf(a, stage);
  const TriangleSoup soup(stage.mesh);
  const Accelerator accelerator = makeAccelerator(soup, report.accelerator);
  if (const auto* kd = std::get_if<KdAccelerator>(&accelerator)) {
    report.tree = &kd->tree();
    report.build_seconds = kd->tree().build_seconds;
  }
  RenderSettings settings;
  settings.width = a.width;
  settings.height = a.height;
  settings.threads = a.threads;
  settings.test = testKind(a.test);
  if (!a.heatmap.empty()) settings.heatmap = a.heatmap[0] == "tests" ? Heatmap::tests : Heatmap::steps;
  RenderResult counted;
  {
    ProgressBar progress("counting");
    settings.progress = progress.callback();
    counted = render(stage.mesh, accelerator, stage.camera, stage.lighting, settings);
  }
  report.statistics = counted.statistics;
  report.statistics.trace_seconds = timedTraces(stage, accelerator, settings, a.repeats);
  writeImage(counted.image, a.output);
  if (!a.heatmap.empty()) writeImage(heatmapImage(counted.heat, a.width, a.height), a.heatmap[1]);
  if (!a.stats_json.empty()) writeFileAtomically(a.stats_json, toJson(report).dump(2) + "\n");
  printTable(report, std::cerr);
}

}  // namespace

void addRenderCommand(CLI::App& app) {
  auto a = std::make_shared<RenderArguments>();
  CLI::App* command = app.add_subcommand("render", "Render a scene and print the statistics of the trace");
  command->add_option("scene", a->scene, "OBJ, PLY or PLY.GZ file (default: the built-in teapot)");
  command->add_option("--tess", a->tessellation, "the built-in teapot's quads per patch side")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  command->add_option("--width", a->width, "image width in pixels")->check(CLI::Range(1, 16384))->capture_default_str();
  command->add_option("--height", a->height, "image height in pixels")->check(CLI::Range(1, 16384))->capture_default_str();
  command->add_option("--camera", a->camera,
                      "course (the course's camera and light) or auto (frames the scene); "
                      "default: course for the built-in teapot, auto otherwise")
      ->check(CLI::IsMember({"course", "auto"}));
  command->add_option("--test", a->test, "ray/triangle test: plain, optimized (the course's), watertight or moller-trumbore "
                      "(the one the leaf blocks use)")
      ->check(CLI::IsMember({"plain", "optimized", "watertight", "moller-trumbore"}))
      ->capture_default_str();
  addAcceleratorOptions(*command, a->accelerator);
  command->add_option("-o,--out", a->output, "image to write: .png, .ppm or .bmp")->capture_default_str();
  command->add_option("--stats-json", a->stats_json, "also write the statistics as JSON to this file");
  command->add_option("--threads", a->threads, "threads tracing tiles of the image (default: all cores)")
      ->check(CLI::Range(1, 256));
  command->add_option("--repeat", a->repeats, "timed traces (without counting); the median is reported")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  command->add_option("--heatmap", a->heatmap, "KIND FILE: false colours of per-pixel work, KIND tests or steps")
      ->expected(2)
      ->each([](const std::string&) {});
  command->callback([command, a] {
    if (!a->heatmap.empty() && a->heatmap[0] != "tests" && a->heatmap[0] != "steps")
      throw CLI::ValidationError("--heatmap", "KIND must be tests or steps, not " + a->heatmap[0]);
  });
  setAction(command, [a] { run(*a); });
}

}  // namespace kdtrace
