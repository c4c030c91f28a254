// kdtrace bench: the engine's quickest k-d tree (unless the options say
// otherwise) against Embree on the same scenes, camera and rays. Every
// image is the course's: one primary ray per pixel and one shadow ray per
// hit. The systems take turns run after run, so that the machine's changing
// load spreads over all of them, and each figure is the median of the runs.

#include "accel/kd/event_lanes.h"
#include "bench/core_probe.h"
#include "bench/engine_packet_worker.h"
#include "bench/engine_queries.h"
#include "bench/parallel_tracer.h"
#include "bench/ray_kinds.h"
#include "cli/accelerator_options.h"
#include "cli/commands.h"
#include "cli/median.h"
#include "cli/output_file.h"
#include "cli/statistics_table.h"
#include "scene/scene_loader.h"
#include "scene/teapot.h"
#ifdef KDTRACE_HAVE_EMBREE
#include "bench/embree_scene.h"
#endif
#ifdef KDTRACE_HAVE_CALLGRIND
#include <valgrind/callgrind.h>
#endif

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

// The -march the build was given (CMakeLists.txt's KDTRACE_ARCH).
#ifndef KDTRACE_ARCH_NAME
#define KDTRACE_ARCH_NAME "the compiler's default"
#endif

namespace kdtrace {
namespace {

// The bench's engine tree unless the options say otherwise: the quickest
// trace measured (quickestOptions), for each scene its own.
AcceleratorArguments quickestTree() {
  AcceleratorArguments a;
  a.accel = "quickest";
  return a;
}

struct BenchArguments {
  std::vector<std::string> scenes = {"teapot", "teapot-100k", "teapot-1.6m", "dragon"};
  std::vector<std::string> systems = {"kdtrace", "embree"};
  std::vector<std::string> modes = {"single", "packet4", "packet8"};
  std::string dragon = "build/data/dragon_vrip.ply.gz";
  std::vector<int> threads = {1, 2};
  int runs = 5;
  std::string json;
  std::string scaling;  // CSV of the scaling study instead of the scenes
  std::size_t scaling_up_to = 1u << 30;  // its largest teapot, in triangles
  std::string test = "moller-trumbore";  // the engine's: moller-trumbore or optimized
  AcceleratorArguments accelerator = quickestTree();
  AcceleratorChoice choice;  // from accelerator, once parsed (for a scene of no triangles)
  std::string versus;        // k-d tree options of a second tree to compare with the first
  bool by_kind = false;      // each kind of ray (single and packets) timed apart instead
  AcceleratorArguments versus_accelerator;  // accelerator with versus applied, once parsed
};

// The engine's tree for a scene of this many triangles: the chosen one's,
// or with versus, the second tree's.
KdTreeOptions treeOptions(const BenchArguments& a, std::size_t triangles, bool versus = false) {
  return finishChoice(versus ? a.versus_accelerator : a.accelerator, triangles).kd;
}

struct BenchScene {
  std::string name;
  Mesh mesh;
  bool course_camera;
  int size;  // width = height
};

BenchScene loadBenchScene(const std::string& name, const BenchArguments& a) {
  if (name == "teapot") return {name, makeTeapot(10), true, 256};
  if (name == "teapot-100k") return {name, makeTeapot(40), true, 256};
  if (name == "teapot-1.6m") return {name, makeTeapot(160), true, 256};
  if (name == "dragon") return {name, loadMesh(a.dragon), false, 512};
  return {name, loadMesh(name), false, 512};
}

// One system's measurement: how to trace an image, and its figures.
struct Measurement {
  std::string system, mode;
  int threads;
  double build_seconds;
  std::function<ImageCounts()> trace;
  std::vector<double> times{};
  ImageCounts counts{};
};

// The processor's name, and what a virtual machine's name may hide (a KVM
// guest calls every generation of AMD's "AMD EPYC"): its family and model,
// and the widest vector instructions it has, which the engine's fastest
// paths use.
std::string cpuName() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::map<std::string, std::string> fields;
  for (std::string line; std::getline(cpuinfo, line) && !line.empty();) {
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    const std::size_t key_end = line.find_last_not_of(" \t", colon - 1);
    fields[line.substr(0, key_end == std::string::npos ? 0 : key_end + 1)] = line.substr(std::min(line.size(), colon + 2));
  }
  if (fields.count("model name") == 0) return "unknown CPU";
  const std::string flags = " " + fields["flags"] + " ";
  const auto has = [&](const char* flag) { return flags.find(std::string(" ") + flag + " ") != std::string::npos; };
  const char* vectors = has("avx512vl") ? "AVX-512" : has("avx2") ? "AVX2" : has("avx") ? "AVX" : "SSE";
  return fields["model name"] + " (family " + fields["cpu family"] + ", model " + fields["model"] + ", " + vectors + ")";
}

// What the engine was compiled for: the build's -march and the widest
// vector paths compiled in, those event_lanes.h chooses (the engine's only
// paths that depend on the instruction set; a build for an older processor
// takes the slower ones on a newer one).
std::string engineBuild() {
  const char* vectors = KDTRACE_EVENT_SCATTER ? "AVX-512" : KDTRACE_EVENT_VECTORS ? "AVX2" : "AVX";
  return std::string("-march=") + KDTRACE_ARCH_NAME + ", " + vectors + " paths";
}

bool contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

// The measurement of the system, mode and thread count (none if not measured).
const Measurement* measurementOf(const std::vector<Measurement>& all, const std::string& system,
                                 const std::string& mode, int threads) {
  for (const Measurement& other : all)
    if (other.system == system && other.mode == mode && other.threads == threads) return &other;
  return nullptr;
}

// Embree's measurement of the same mode and threads.
const Measurement* comparator(const std::vector<Measurement>& all, const Measurement& m) {
  return measurementOf(all, "embree", m.mode, m.threads);
}

// The same system's and mode's one-thread measurement, for a measurement
// with more threads (none for one thread).
const Measurement* oneThreadOf(const std::vector<Measurement>& all, const Measurement& m) {
  return m.threads == 1 ? nullptr : measurementOf(all, m.system, m.mode, 1);
}

// Calls f with the engine's test that --test names: f(MollerTrumboreTest{})
// or f(OptimizedTest{}), the two the packet tracer has.
template <typename F>
void withEngineTest(const std::string& test, F f) {
  if (test == "optimized") f(OptimizedTest{});
  else f(MollerTrumboreTest{});
}

// A measurement of the system's mode, if modes names it: the image traced
// on threads, each thread with the worker make_worker() gives.
template <typename MakeWorker>
void addMeasurement(const char* system, const char* mode, const std::vector<std::string>& modes, int threads,
                    double build, const Camera& camera, const CourseLighting& lighting, int size,
                    MakeWorker make_worker, std::vector<Measurement>& measurements) {
  if (!contains(modes, mode)) return;
  measurements.push_back({system, mode, threads, build, [&camera, &lighting, size, threads, make_worker] {
                            return traceImage(camera, lighting, size, size, threads, make_worker);
                          }});
}

// The engine's ways of tracing the image with the test: single rays,
// packets of four and of eight.
template <typename Test>
void addEngineMeasurements(const KdAccelerator& engine, double build, const Camera& camera,
                           const CourseLighting& lighting, int size, int threads, const std::vector<std::string>& modes,
                           std::vector<Measurement>& measurements, const char* system = "kdtrace") {
  using Queries = EngineQueries<KdAccelerator, Test>;
  const auto add = [&](const char* mode, auto make_worker) {
    addMeasurement(system, mode, modes, threads, build, camera, lighting, size, make_worker, measurements);
  };
  add("single", [&engine] { return SingleRayWorker<Queries>{Queries(engine)}; });
  add("packet4", [&engine] { return EnginePacketWorker<Lanes4, Test>(engine); });
  add("packet8", [&engine] { return EnginePacketWorker<Lanes8, Test>(engine); });
}

#ifdef KDTRACE_HAVE_EMBREE
// Embree's: rtcIntersect1 and rtcOccluded1, packets of four and of eight.
void addEmbreeMeasurements(const EmbreeScene& e, double build, const Camera& camera, const CourseLighting& lighting,
                           int size, int threads, const std::vector<std::string>& modes,
                           std::vector<Measurement>& measurements) {
  const auto add = [&](const char* mode, auto make_worker) {
    addMeasurement("embree", mode, modes, threads, build, camera, lighting, size, make_worker, measurements);
  };
  add("single", [&e] { return SingleRayWorker<EmbreeSingleQueries>{EmbreeSingleQueries(e)}; });
  add("packet4", [&e] { return EmbreePacketWorker<4>(e); });
  add("packet8", [&e] { return EmbreePacketWorker<8>(e); });
}
#endif

// The probes timed before each run of images: [run][core].
using CoreProbes = std::vector<std::vector<double>>;

// Both probes of core_probe.h, run by run.
struct MachineProbes {
  CoreProbes arithmetic, cache;
};

// Both probes on every core, appended to probes as a run's.
void probeMachine(MachineProbes& probes) {
  probes.arithmetic.push_back(coreProbesNanoseconds());
  probes.cache.push_back(cacheProbesNanoseconds());
}

// Traces every measurement's image runs times, the measurements taking
// turns, and returns the probes timed on every core before each run
// (core_probe.h). Under callgrind with --instr-atstart=no only these traces
// are counted: with --systems and --modes naming one, the instructions (and
// simulated cache misses) of its images alone.
MachineProbes traceInTurns(int runs, std::vector<Measurement>& measurements) {
  MachineProbes probes;
  for (int run = 0; run < runs; ++run) {
    probeMachine(probes);  // not counted under callgrind
#ifdef KDTRACE_HAVE_CALLGRIND
    CALLGRIND_START_INSTRUMENTATION;
#endif
    for (Measurement& m : measurements) {
      auto start = std::chrono::steady_clock::now();
      m.counts = m.trace();
      m.times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
#ifdef KDTRACE_HAVE_CALLGRIND
    CALLGRIND_STOP_INSTRUMENTATION;
#endif
  }
  return probes;
}

// The scene's camera and light: the course's, or framing the scene.
struct SceneView {
  Camera camera;
  CourseLighting lighting;
};

SceneView viewOf(const BenchScene& scene) {
  Bounds3 box;
  for (const Vec3& p : scene.mesh.positions) box.extend(p);
  const Camera camera =
      scene.course_camera ? Camera::course(scene.size, scene.size) : Camera::framing(box, scene.size, scene.size);
  return {camera, scene.course_camera ? CourseLighting() : CourseLighting::relativeTo(camera, box)};
}

// Each run's probe of its quietest core (pick: least) or of its busiest
// (most).
std::vector<double> eachRuns(const CoreProbes& probes, double (*pick)(const std::vector<double>&)) {
  std::vector<double> figures;
  for (const std::vector<double>& run : probes) figures.push_back(pick(run));
  return figures;
}

// The runs on the quietest machine the bench saw: those whose busiest core
// probed within a quarter of the quietest run's busiest (on the AMD EPYC
// guests about 0.9 to 1.0 ns a core of its own, up to 2.2 a shared one),
// and of them those whose slowest cache probe read at most twice the least
// of theirs (on the Zen 5 guest about 5 to 40 ns with the caches to
// itself, 120 to 160 with them thrashed). One run at least.
std::vector<bool> quietestRuns(const MachineProbes& probes) {
  const std::vector<double> busiest = eachRuns(probes.arithmetic, most);
  const std::vector<double> slowest_cache = eachRuns(probes.cache, most);
  const double bar = 1.25 * least(busiest);
  std::vector<double> quiet_cores_cache;
  for (std::size_t run = 0; run < busiest.size(); ++run)
    if (busiest[run] <= bar) quiet_cores_cache.push_back(slowest_cache[run]);
  const double cache_bar = 2 * least(quiet_cores_cache);
  std::vector<bool> quiet;
  for (std::size_t run = 0; run < busiest.size(); ++run)
    quiet.push_back(busiest[run] <= bar && slowest_cache[run] <= cache_bar);
  return quiet;
}

// The runs whose cores probed alike, the busiest within a tenth of the
// quietest. The tiles go to whichever thread is free, so a two-thread image
// runs at the sum of its cores' speeds and a one-thread image at one's: on
// cores that differ (one shared with another tenant's hyperthread) the
// speed-up measures how much they differ as much as how the tracer scales.
// The engine loses more of its speed on a shared core than Embree does
// (performance-log.md), so that its speed-up on unlike cores falls further
// below two than Embree's.
std::vector<bool> alikeCoreRuns(const CoreProbes& probes) {
  std::vector<bool> alike;
  for (const std::vector<double>& run : probes) alike.push_back(most(run) <= 1.1 * least(run));
  return alike;
}

// The median of a's image time over b's, run by run, over the runs marked.
double medianRatio(const Measurement& a, const Measurement& b, const std::vector<bool>& runs) {
  std::vector<double> ratios;
  for (std::size_t run = 0; run < runs.size(); ++run)
    if (runs[run]) ratios.push_back(a.times[run] / b.times[run]);
  return median(ratios);
}

double buildSecondsOf(const KdAccelerator& engine) { return engine.tree().build_seconds; }
#ifdef KDTRACE_HAVE_EMBREE
double buildSecondsOf(const EmbreeScene& embree) { return embree.buildSeconds(); }
#endif

// A structure built again and again, the systems' builds taking turns: the
// last build, to be traced, and the seconds of each, whose median is
// reported (this machine's speed drifts, and one build is one sample of
// the drift). Each build runs while the one before it still holds its
// memory (the caller makes the next before handing it over), so that each
// builds into fresh pages as a program's first build does (Embree's 1.6 M
// teapot builds in 0.6 s rather than 1.0 into memory just freed,
// kdtrace's in about the same time either way).
template <typename Structure>
struct Builds {
  std::unique_ptr<Structure> last;
  std::vector<double> seconds;

  void add(std::unique_ptr<Structure> next) {
    seconds.push_back(buildSecondsOf(*next));
    last = std::move(next);
  }
  double medianSeconds() const { return median(seconds); }
};

nlohmann::ordered_json benchScene(const BenchScene& scene, const BenchArguments& a) {
  const int size = scene.size;
  const auto [camera, lighting] = viewOf(scene);
  const TriangleSoup soup(scene.mesh);
  std::cerr << "bench: " << scene.name << ", " << scene.mesh.triangles.size() << " triangles: building\n";
  // A tree per thread count, built with that many threads (the trees are
  // the same; the build times are not). Each system builds as many times
  // as it traces images (Builds). All builds with one thread count come
  // before those with the next: Embree's task scheduler keeps the threads a
  // device has started, so a one-thread device made after a two-thread one
  // builds with two.
  const std::size_t counts = a.threads.size();
  std::vector<Builds<KdAccelerator>> engines(counts);
#ifdef KDTRACE_HAVE_EMBREE
  std::vector<Builds<EmbreeScene>> embree(counts);
#endif
  const bool with_engine = contains(a.systems, "kdtrace");
  [[maybe_unused]] const bool with_embree = contains(a.systems, "embree");  // used only with Embree
  const KdTreeOptions engine_options = treeOptions(a, soup.size());
  for (std::size_t i = 0; i < counts; ++i) {
    KdTreeOptions options = engine_options;
    options.build_threads = static_cast<unsigned>(a.threads[i]);
    for (int run = 0; run < a.runs; ++run) {
      if (with_engine) engines[i].add(std::make_unique<KdAccelerator>(soup, buildKdTree(soup, options)));
#ifdef KDTRACE_HAVE_EMBREE
      if (with_embree) embree[i].add(std::make_unique<EmbreeScene>(scene.mesh, a.threads[i]));
#endif
    }
  }
  std::vector<Measurement> measurements;
  for (std::size_t i = 0; i < counts && engines[i].last; ++i) {
    withEngineTest(a.test, [&](auto test) {
      addEngineMeasurements<decltype(test)>(*engines[i].last, engines[i].medianSeconds(), camera, lighting, size,
                                            a.threads[i], a.modes, measurements);
    });
  }
#ifdef KDTRACE_HAVE_EMBREE
  for (std::size_t i = 0; i < counts && embree[i].last; ++i)
    addEmbreeMeasurements(*embree[i].last, embree[i].medianSeconds(), camera, lighting, size, a.threads[i], a.modes,
                          measurements);
#endif
  const MachineProbes probes = traceInTurns(a.runs, measurements);
  nlohmann::ordered_json result;
  result["scene"] = scene.name;
  result["triangles"] = scene.mesh.triangles.size();
  result["image"] = std::to_string(size) + " x " + std::to_string(size);
  result["camera"] = scene.course_camera ? "course" : "auto";
  if (with_engine) {
    result["tree_bytes_per_triangle"] = double(engines.front().last->tree().bytes()) / double(soup.size());
    result["intersection_cost"] = engine_options.intersection_cost;
  }
#ifdef KDTRACE_HAVE_EMBREE
  if (with_embree) result["embree_bytes_per_triangle"] = double(embree.front().last->bvhBytes()) / double(soup.size());
#endif
  result["core_probe_ns"] = probes.arithmetic;
  result["cache_probe_ns"] = probes.cache;
  const std::vector<bool> quiet = quietestRuns(probes);
  result["quietest_runs"] = std::count(quiet.begin(), quiet.end(), true);
  const std::vector<bool> alike = alikeCoreRuns(probes.arithmetic);
  const auto alike_runs = std::count(alike.begin(), alike.end(), true);
  result["alike_core_runs"] = alike_runs;
  for (const Measurement& m : measurements) {
    const double seconds = median(m.times);
    const double rays = double(size) * size + double(m.counts.hits);
    nlohmann::ordered_json j;
    j["system"] = m.system;
    j["mode"] = m.mode;
    j["threads"] = m.threads;
    j["build_seconds"] = m.build_seconds;
    j["trace_ms"] = seconds * 1000;
    // The images' spread, to tell a quiet run from a disturbed one.
    j["trace_ms_least"] = least(m.times) * 1000;
    j["trace_ms_most"] = most(m.times) * 1000;
    // Run by run, beside the scene's core probes.
    for (double time : m.times) j["trace_ms_runs"].push_back(time * 1000);
    j["mrays_per_second"] = rays / seconds / 1e6;
    j["hits"] = m.counts.hits;
    j["occluded"] = m.counts.occluded;
    if (const Measurement* e = comparator(measurements, m); e && m.system != "embree") {
      j["ratio_to_embree"] = seconds / median(e->times);
      j["ratio_to_embree_quietest"] = medianRatio(m, *e, quiet);
    }
    if (const Measurement* one = oneThreadOf(measurements, m)) {
      j["speedup_over_one_thread"] = medianRatio(*one, m, std::vector<bool>(m.times.size(), true));
      if (alike_runs > 0) j["speedup_over_one_thread_alike_cores"] = medianRatio(*one, m, alike);
    }
    result["results"].push_back(j);
  }
  return result;
}

// A figure of a JSON record as text in printf's format, or missing where
// the record has none.
std::string figure(const nlohmann::ordered_json& record, const char* key, const char* format,
                   const char* missing = "-") {
  if (!record.contains(key)) return missing;
  char text[24];
  std::snprintf(text, sizeof text, format, record[key].get<double>());
  return text;
}

// One of the scene's probes (its list under key, a figure per core and
// run), each core's least, median and most over the runs; nothing where
// the scene has none.
void printProbe(const nlohmann::ordered_json& s, const char* key, const char* heading) {
  if (!s.contains(key)) return;
  const CoreProbes probes = s[key].get<CoreProbes>();
  std::printf("  %s:", heading);
  for (std::size_t core = 0; core < probes.front().size(); ++core) {
    std::vector<double> runs;
    for (const std::vector<double>& run : probes) runs.push_back(run[core]);
    std::printf("%s core %zu %.2f / %.2f / %.2f", core == 0 ? "" : ",", core, least(runs), median(runs), most(runs));
  }
  std::printf("\n");
}

// The scene's probes (core_probe.h).
void printCoreProbes(const nlohmann::ordered_json& s) {
  printProbe(s, "core_probe_ns",
             "core probe before the runs, ns a round (least / median / most; higher: the core was shared)");
  printProbe(s, "cache_probe_ns",
             "cache probe before the runs, ns a load (least / median / most; higher: its caches were shared)");
}

void printScene(const nlohmann::ordered_json& s) {
  std::printf("\n%s: %s triangles, %s, %s camera", s["scene"].get<std::string>().c_str(),
              std::to_string(s["triangles"].get<std::size_t>()).c_str(), s["image"].get<std::string>().c_str(),
              s["camera"].get<std::string>().c_str());
  if (s.contains("tree_bytes_per_triangle"))
    std::printf("; tree %.1f bytes per triangle, intersection cost %g", s["tree_bytes_per_triangle"].get<double>(),
                s["intersection_cost"].get<double>());
  if (s.contains("embree_bytes_per_triangle"))
    std::printf("; Embree's BVH %.1f bytes per triangle", s["embree_bytes_per_triangle"].get<double>());
  std::printf("\n");
  std::printf("  %-13s %-8s %7s %9s %10s %9s %9s %9s %8s %9s %9s %6s\n", "system", "rays", "threads", "build s",
              "trace ms", "Mrays/s", "hits", "occluded", "/ embree", "quietest", "speed-up", "alike");
  for (const auto& r : s["results"]) {
    const std::string ratio = figure(r, "ratio_to_embree", "%.2f", "");
    const std::string quietest = figure(r, "ratio_to_embree_quietest", "%.2f", "");
    const std::string speedup = figure(r, "speedup_over_one_thread", "%.2f", "");
    const std::string alike = figure(r, "speedup_over_one_thread_alike_cores", "%.2f", "");
    std::printf("  %-13s %-8s %7d %9.3f %10.2f %9.1f %9llu %9llu %8s %9s %9s %6s\n",
                r["system"].get<std::string>().c_str(), r["mode"].get<std::string>().c_str(),
                r["threads"].get<int>(), r["build_seconds"].get<double>(), r["trace_ms"].get<double>(),
                r["mrays_per_second"].get<double>(), static_cast<unsigned long long>(r["hits"].get<std::uint64_t>()),
                static_cast<unsigned long long>(r["occluded"].get<std::uint64_t>()), ratio.c_str(), quietest.c_str(),
                speedup.c_str(), alike.c_str());
  }
  printCoreProbes(s);
  std::printf("  quietest: the median of the runs' ratios over the %d runs whose busiest core probed within a "
              "quarter of the quietest run's and whose cache probes read at most twice the least of those\n",
              s["quietest_runs"].get<int>());
  std::printf("  speed-up: the median of the runs' one-thread image time over this one's; alike: over the %d runs "
              "whose cores probed within a tenth of each other\n",
              s["alike_core_runs"].get<int>());
}

// The medians over the runs of the quietest core's probe and of the
// busiest's, as "least,most": a one-thread image may run on any of the
// cores, so a row shows both (of the arithmetic probe, 1.0,1.0 a quiet
// machine here, 1.0,1.7 one core shared).
std::string probeRange(const CoreProbes& probes) {
  return std::to_string(median(eachRuns(probes, least))) + "," + std::to_string(median(eachRuns(probes, most)));
}

// The scaling study's structures over one teapot, built as a scene's bench
// builds them (Builds), one thread, the systems taking turns.
struct ScalingStructures {
  Builds<KdAccelerator> classic, engine;
#ifdef KDTRACE_HAVE_EMBREE
  Builds<EmbreeScene> embree;
#endif

  ScalingStructures(const Mesh& mesh, const TriangleSoup& soup, const BenchArguments& a) {
    KdTreeOptions engine_options = treeOptions(a, soup.size());
    engine_options.build_threads = 1;
    for (int run = 0; run < a.runs; ++run) {
      classic.add(std::make_unique<KdAccelerator>(soup, buildKdTree(soup, classicOptions())));
      engine.add(std::make_unique<KdAccelerator>(soup, buildKdTree(soup, engine_options)));
#ifdef KDTRACE_HAVE_EMBREE
      embree.add(std::make_unique<EmbreeScene>(mesh, 1));
#endif
    }
  }
};

// Build time and trace time per ray against the number of triangles, for
// teapot tessellations from about 1,000 to 1.6 million triangles, one
// thread, the course camera at 256 x 256: the classic tree and brute force
// with the course's test, the bench's tree with its own, and Embree. The
// medians of runs builds and runs images of each, the bench's tree and
// Embree tracing in turns as in a scene's bench. The classic tree traces
// its images apart, after them (on the 1.6 M teapot one takes some 20 s,
// after which the next system's image would start with caches full of the
// classic tree); brute force, which builds nothing, traces one image
// before the builds, and only while that takes seconds, not hours. Each row
// gives the arithmetic and cache probes (probeRange) of the runs its images
// were traced in, so that a row measured on a shared core, or with its
// caches thrashed, can be told apart.
void scalingStudy(const BenchArguments& a) {
  std::ofstream csv(a.scaling + ".part");
  csv << "system,triangles,build_seconds,trace_seconds_per_ray,core_probe_least_ns,core_probe_most_ns,"
         "cache_probe_least_ns,cache_probe_most_ns\n";
  const Camera camera = Camera::course(256, 256);
  const CourseLighting lighting;
  const std::vector<std::string> single = {"single"};
  for (int n : {4, 6, 10, 20, 40, 80, 160}) {
    const Mesh mesh = makeTeapot(n);
    const TriangleSoup soup(mesh);
    if (soup.size() > a.scaling_up_to) break;
    std::cerr << "scaling: " << soup.size() << " triangles\n";
    std::vector<Measurement> brute, classic, measurements;
    const BruteForce brute_force(soup);
    using BruteQueries = EngineQueries<BruteForce, OptimizedTest>;
    if (soup.size() <= 7000)
      addMeasurement("brute", "single", single, 1, 0.0, camera, lighting, 256,
                     [&] { return SingleRayWorker<BruteQueries>{BruteQueries(brute_force)}; }, brute);
    const MachineProbes brute_probes = traceInTurns(1, brute);
    const ScalingStructures built(mesh, soup, a);
    withEngineTest(a.test, [&](auto test) {
      addEngineMeasurements<decltype(test)>(*built.engine.last, built.engine.medianSeconds(), camera, lighting, 256,
                                            1, single, measurements);
    });
#ifdef KDTRACE_HAVE_EMBREE
    addEmbreeMeasurements(*built.embree.last, built.embree.medianSeconds(), camera, lighting, 256, 1, single,
                          measurements);
#endif
    const MachineProbes probes = traceInTurns(a.runs, measurements);
    addEngineMeasurements<OptimizedTest>(*built.classic.last, built.classic.medianSeconds(), camera, lighting, 256, 1,
                                         single, classic, "classic");
    const MachineProbes classic_probes = traceInTurns(a.runs, classic);
    const auto write_rows = [&](const std::vector<Measurement>& group, const MachineProbes& group_probes) {
      for (const Measurement& m : group)
        csv << m.system << "," << soup.size() << "," << m.build_seconds << ","
            << median(m.times) / (256.0 * 256 + double(m.counts.hits)) << "," << probeRange(group_probes.arithmetic)
            << "," << probeRange(group_probes.cache) << "\n";
    };
    write_rows(brute, brute_probes);
    write_rows(classic, classic_probes);
    write_rows(measurements, probes);
    csv.flush();
  }
  csv.close();
  if (!csv || std::rename((a.scaling + ".part").c_str(), a.scaling.c_str()) != 0)
    throw std::runtime_error(a.scaling + ": cannot write the file");
}

// --versus: the bench's tree (A) against a second tree (B, the options
// given applied on top of the first's), both traced with one thread, image
// by image in turns; per mode the median of the runs' ratios B / A. Images
// traced next to each other share the machine's speed of the moment, so
// the ratios spread far less than separate runs do (separate runs differ
// by 10 % here). Where a tree's memory lands matters too: with one tree
// each, built and traced A then B, an identical second tree traced the
// 1.6 M teapot 2 to 4 % faster, the first tree built being the slow one.
// So a first tree is built and kept but not traced, then each tree twice
// in the order A B B A; each run traces the four in that order, its ratio
// the pair of B's times over the pair of A's.
void versusStudy(const BenchArguments& a) {
  std::printf("kdtrace bench --versus \"%s\" on %s; medians of %d ratios, one thread\n", a.versus.c_str(),
              cpuName().c_str(), a.runs);
  std::printf("  %-26s %-8s %10s %10s %8s %15s %15s\n", "scene", "rays", "A ms", "B ms", "B / A", "hits A / B",
              "occluded A / B");
  for (const std::string& name : a.scenes) {
    const BenchScene scene = loadBenchScene(name, a);
    const auto [camera, lighting] = viewOf(scene);
    const TriangleSoup soup(scene.mesh);
    std::cerr << "bench: " << scene.name << ", " << scene.mesh.triangles.size() << " triangles: building\n";
    const KdTreeOptions options_a = treeOptions(a, soup.size()), options_b = treeOptions(a, soup.size(), true);
    const KdTree first_build = buildKdTree(soup, options_a);  // kept, not traced
    const KdAccelerator a1(soup, buildKdTree(soup, options_a));
    const KdAccelerator b1(soup, buildKdTree(soup, options_b));
    const KdAccelerator b2(soup, buildKdTree(soup, options_b));
    const KdAccelerator a2(soup, buildKdTree(soup, options_a));
    std::vector<Measurement> measurements;
    withEngineTest(a.test, [&](auto test) {
      for (const auto& [engine, system] :
           {std::pair{&a1, "A"}, std::pair{&b1, "B"}, std::pair{&b2, "B"}, std::pair{&a2, "A"}})
        addEngineMeasurements<decltype(test)>(*engine, 0, camera, lighting, scene.size, 1, a.modes, measurements,
                                              system);
    });
    traceInTurns(a.runs, measurements);
    const std::size_t modes = measurements.size() / 4;
    for (std::size_t k = 0; k < modes; ++k) {
      const Measurement &m_a1 = measurements[k], &m_b1 = measurements[modes + k];
      const Measurement &m_b2 = measurements[2 * modes + k], &m_a2 = measurements[3 * modes + k];
      std::vector<double> ratios, times_a, times_b;
      for (std::size_t run = 0; run < m_a1.times.size(); ++run) {
        times_a.push_back((m_a1.times[run] + m_a2.times[run]) / 2);
        times_b.push_back((m_b1.times[run] + m_b2.times[run]) / 2);
        ratios.push_back(times_b.back() / times_a.back());
      }
      const auto pair = [](std::uint64_t x, std::uint64_t y) { return std::to_string(x) + " / " + std::to_string(y); };
      std::printf("  %-26s %-8s %10.2f %10.2f %8.3f %15s %15s\n",
                  (scene.name + " (" + std::to_string(soup.size()) + ")").c_str(), m_a1.mode.c_str(),
                  median(times_a) * 1000, median(times_b) * 1000, median(ratios),
                  pair(m_a1.counts.hits, m_b1.counts.hits).c_str(),
                  pair(m_a1.counts.occluded, m_b1.counts.occluded).c_str());
    }
    std::fflush(stdout);
  }
}

// The figures' setting: the machine, the runs, the tree and test, and
// Embree's version (null without it).
nlohmann::ordered_json benchHeader(const BenchArguments& a) {
  nlohmann::ordered_json all;
  all["cpu"] = cpuName();
  all["cores"] = std::thread::hardware_concurrency();
  all["engine_build"] = engineBuild();
  all["runs"] = a.runs;
  all["accelerator"] = configuration(a.choice);
  all["test"] = a.test;
#ifdef KDTRACE_HAVE_EMBREE
  all["embree"] = RTC_VERSION_STRING;
#else
  all["embree"] = nullptr;
  std::cerr << "bench: built without Embree (install libembree-dev and rebuild): the engine alone\n";
#endif
  return all;
}

// One set of rays timed in --by-kind: the primary rays, and whether each
// one's shadow ray is traced after it.
struct RaySet {
  const std::vector<Ray>* rays;
  bool shadows;
};

// A set's median seconds for kdtrace and Embree, and kdtrace's counts.
struct SetFigures {
  double kdtrace = 0, embree = 0;
  TraceCounts counts;

  SetFigures& operator-=(const SetFigures& o) {
    kdtrace -= o.kdtrace;
    embree -= o.embree;
    counts -= o.counts;
    return *this;
  }
};

// The median seconds of each of `sets` sets of rays, traced runs times, set
// after set, kdtrace's and Embree's (where compared) in turns: kdtrace(k)
// and embree(k) trace set k and return the seconds they took. Each run's
// probes are appended to probes.
template <typename TraceKdtrace, typename TraceEmbree>
std::vector<SetFigures> timeInTurns(std::size_t sets, int runs, bool compared, TraceKdtrace kdtrace,
                                    TraceEmbree embree, MachineProbes& probes) {
  std::vector<std::vector<double>> kdtrace_times(sets), embree_times(sets);
  for (int run = 0; run < runs; ++run) {
    probeMachine(probes);
    for (std::size_t k = 0; k < sets; ++k) {
      kdtrace_times[k].push_back(kdtrace(k));
      if (compared) embree_times[k].push_back(embree(k));
    }
  }
  std::vector<SetFigures> figures(sets);
  for (std::size_t k = 0; k < sets; ++k) {
    figures[k].kdtrace = median(kdtrace_times[k]);
    if (compared) figures[k].embree = median(embree_times[k]);
  }
  return figures;
}

// Each set's figures (timeInTurns), and kdtrace's counts from its counting
// queries.
template <typename Queries, typename CountingQueries, typename Comparator>
std::vector<SetFigures> measureSets(const std::vector<RaySet>& sets, const CourseLighting& lighting, int runs,
                                    Queries& kdtrace, CountingQueries& counting, Comparator* embree,
                                    MachineProbes& probes) {
  std::vector<SetFigures> figures = timeInTurns(
      sets.size(), runs, embree != nullptr,
      [&](std::size_t k) { return traceKind(kdtrace, *sets[k].rays, lighting, sets[k].shadows); },
      [&](std::size_t k) { return traceKind(*embree, *sets[k].rays, lighting, sets[k].shadows); }, probes);
  for (std::size_t k = 0; k < sets.size(); ++k) {
    const TraceCounts before = counting.counts();
    traceKind(counting, *sets[k].rays, lighting, sets[k].shadows);
    figures[k].counts = counting.counts();
    figures[k].counts -= before;
  }
  return figures;
}

// A kind's row: its figures per ray (or per packet, unit "packets"), with
// kdtrace's counts where they were counted; none for a kind the image has
// no rays of.
nlohmann::ordered_json kindRow(const std::string& kind, const char* unit, std::size_t number, const SetFigures& f,
                               bool compared, bool counted) {
  nlohmann::ordered_json j;
  j["kind"] = kind;
  j[unit] = number;
  if (number == 0) return j;
  const double n = double(number);
  j["kdtrace_ns"] = f.kdtrace / n * 1e9;
  if (compared) j["embree_ns"] = f.embree / n * 1e9;
  if (!counted) return j;
  j["steps"] = double(f.counts.traversal_steps) / n;
  j["box_blocks"] = double(f.counts.cluster_box_blocks) / n;
  j["leaves"] = double(f.counts.leaves_visited) / n;
  j["tests"] = double(f.counts.intersection_tests) / n;
  return j;
}

// --by-kind's single rays: the image's primary rays that miss the scene's
// box, that miss inside it and that hit, and the shadow rays that reach
// the light and that are occluded, kdtrace's and Embree's (where given)
// taking turns; figures per ray.
template <typename Test, typename Comparator>
void addSingleRayKinds(const KdAccelerator& engine, const Camera& camera, const CourseLighting& lighting, int size,
                       int runs, Comparator* embree, nlohmann::ordered_json& kinds, MachineProbes& probes) {
  EngineQueries<KdAccelerator, Test> queries(engine);
  EngineQueries<KdAccelerator, Test, true> counting(engine);
  const RayKinds rays = classifyRays(camera, lighting, size, engine.tree().boxes[0], queries);
  std::vector<SetFigures> f = measureSets({{&rays.missing_box, false},
                                           {&rays.missing_inside, false},
                                           {&rays.hitting, false},
                                           {&rays.lit, false},
                                           {&rays.lit, true},
                                           {&rays.shadowed, false},
                                           {&rays.shadowed, true}},
                                          lighting, runs, queries, counting, embree, probes);
  f[4] -= f[3];
  f[6] -= f[5];
  const bool compared = embree != nullptr;
  kinds.push_back(kindRow("primary, misses the box", "rays", rays.missing_box.size(), f[0], compared, true));
  kinds.push_back(kindRow("primary, misses inside it", "rays", rays.missing_inside.size(), f[1], compared, true));
  kinds.push_back(kindRow("primary, hits", "rays", rays.hitting.size(), f[2], compared, true));
  kinds.push_back(kindRow("shadow, reaches the light", "rays", rays.lit.size(), f[4], compared, true));
  kinds.push_back(kindRow("shadow, occluded", "rays", rays.shadowed.size(), f[6], compared, true));
}

// --by-kind's packets of Width rays: the image's primary packets, and the
// shadow packets of those with a hit (timed as the pairs less the
// primaries), kdtrace's and Embree's (where given) taking turns; figures
// per packet.
template <int Width, typename EngineWorker, typename EmbreeWorker>
void addPacketKinds(const Camera& camera, const CourseLighting& lighting, int size, int runs, EngineWorker& kdtrace,
                    EmbreeWorker* embree, nlohmann::ordered_json& kinds, MachineProbes& probes) {
  const std::vector<PixelPacket<Width>> packets = imagePackets<Width>(camera, size);
  std::size_t with_hits = 0;
  for (const PixelPacket<Width>& packet : packets) {
    ImageCounts counts;
    kdtrace.tracePacket(packet, lighting, false, counts);
    with_hits += counts.hits > 0;
  }
  // Set 0 the primary packets alone, set 1 with their shadow packets.
  std::vector<SetFigures> f = timeInTurns(
      2, runs, embree != nullptr, [&](std::size_t k) { return tracePackets(kdtrace, packets, lighting, k == 1); },
      [&](std::size_t k) { return tracePackets(*embree, packets, lighting, k == 1); }, probes);
  f[1] -= f[0];
  const std::string name = "packets of " + std::to_string(Width);
  kinds.push_back(kindRow(name + ", primary", "packets", packets.size(), f[0], embree != nullptr, false));
  kinds.push_back(kindRow(name + ", shadow", "packets", with_hits, f[1], embree != nullptr, false));
}

// --by-kind: a scene's image split by kind of ray (ray_kinds.h), each kind
// traced apart, kdtrace and Embree taking turns, one thread: where each
// system's time goes. The single rays' kinds, and the packets' of the
// widths --modes names.
nlohmann::ordered_json kindsOfScene(const BenchScene& scene, const BenchArguments& a) {
  const auto [camera, lighting] = viewOf(scene);
  const TriangleSoup soup(scene.mesh);
  std::cerr << "bench: " << scene.name << ", " << scene.mesh.triangles.size() << " triangles: building\n";
  const KdAccelerator engine(soup, buildKdTree(soup, treeOptions(a, soup.size())));
#ifdef KDTRACE_HAVE_EMBREE
  const EmbreeScene embree_scene(scene.mesh, 1);
  EmbreeSingleQueries embree_queries(embree_scene);
  EmbreeSingleQueries* embree = contains(a.systems, "embree") ? &embree_queries : nullptr;
#else
  EngineQueries<KdAccelerator>* embree = nullptr;  // no comparator
#endif
  nlohmann::ordered_json result;
  result["scene"] = scene.name;
  result["triangles"] = scene.mesh.triangles.size();
  nlohmann::ordered_json& kinds = result["kinds"];
  MachineProbes probes;
  withEngineTest(a.test, [&](auto test) {
    if (contains(a.modes, "single"))
      addSingleRayKinds<decltype(test)>(engine, camera, lighting, scene.size, a.runs, embree, kinds, probes);
    const auto packet_kinds = [&](auto lanes) {
      constexpr int kWidth = decltype(lanes)::kWidth;
      EnginePacketWorker<decltype(lanes), decltype(test)> kdtrace_packets(engine);
#ifdef KDTRACE_HAVE_EMBREE
      EmbreePacketWorker<kWidth> embree_worker(embree_scene);
      EmbreePacketWorker<kWidth>* embree_packets = embree ? &embree_worker : nullptr;
#else
      decltype(kdtrace_packets)* embree_packets = nullptr;  // no comparator
#endif
      addPacketKinds<kWidth>(camera, lighting, scene.size, a.runs, kdtrace_packets, embree_packets, kinds, probes);
    };
    if (contains(a.modes, "packet4")) packet_kinds(Lanes4());
    if (contains(a.modes, "packet8")) packet_kinds(Lanes8());
  });
  result["core_probe_ns"] = probes.arithmetic;
  result["cache_probe_ns"] = probes.cache;
  return result;
}

void printKinds(const nlohmann::ordered_json& s) {
  std::printf("\n%s: %s triangles\n", s["scene"].get<std::string>().c_str(),
              std::to_string(s["triangles"].get<std::size_t>()).c_str());
  std::printf("  %-26s %8s %11s %11s %9s %8s %7s %7s %7s\n", "kind (per ray or packet)", "number", "kdtrace ns",
              "embree ns", "/ embree", "steps", "boxes", "leaves", "tests");
  for (const auto& k : s["kinds"]) {
    std::string ratio = "-";
    if (k.contains("embree_ns") && k["embree_ns"].get<double>() > 0) {
      char text[24];
      std::snprintf(text, sizeof text, "%.2f", k["kdtrace_ns"].get<double>() / k["embree_ns"].get<double>());
      ratio = text;
    }
    const std::size_t number = (k.contains("rays") ? k["rays"] : k["packets"]).get<std::size_t>();
    std::printf("  %-26s %8zu %11s %11s %9s %8s %7s %7s %7s\n", k["kind"].get<std::string>().c_str(), number,
                figure(k, "kdtrace_ns", "%.1f").c_str(), figure(k, "embree_ns", "%.1f").c_str(), ratio.c_str(),
                figure(k, "steps", "%.2f").c_str(), figure(k, "box_blocks", "%.2f").c_str(),
                figure(k, "leaves", "%.2f").c_str(), figure(k, "tests", "%.2f").c_str());
  }
  printCoreProbes(s);
}

// Each scene of the arguments through study(scene, a), its figures printed
// by print as they come, then all of them under the header as JSON where
// --json asks.
template <typename Study, typename Print>
void studyScenes(const BenchArguments& a, nlohmann::ordered_json all, Study study, Print print) {
  for (const std::string& name : a.scenes) {
    nlohmann::ordered_json scene = study(loadBenchScene(name, a), a);
    print(scene);
    std::fflush(stdout);
    all["scenes"].push_back(scene);
  }
  if (!a.json.empty()) writeFileAtomically(a.json, all.dump(2) + "\n");
}

void kindsStudy(const BenchArguments& a) {
  std::printf("kdtrace bench --by-kind on %s; medians of %d runs, one thread, kdtrace %s, test %s; per ray or "
              "packet\n",
              cpuName().c_str(), a.runs, a.choice.name.c_str(), a.test.c_str());
  studyScenes(a, benchHeader(a), kindsOfScene, printKinds);
}

void run(const BenchArguments& a) {
  if (!a.scaling.empty()) return scalingStudy(a);
  if (!a.versus.empty()) return versusStudy(a);
  if (a.by_kind) return kindsStudy(a);
#ifndef KDTRACE_HAVE_EMBREE
  if (!contains(a.systems, "kdtrace"))
    throw std::invalid_argument("bench: --systems embree, but kdtrace was built without Embree (scripts/bench installs it)");
#endif
  nlohmann::ordered_json all = benchHeader(a);
  // The configuration of a scene of no triangles: a preset whose costs
  // depend on the scene's size gives each scene's cost in its heading.
  std::printf("kdtrace bench on %s, %u cores; kdtrace built for %s; medians of %d runs; kdtrace %s, test %s: %s\n",
              all["cpu"].get<std::string>().c_str(), all["cores"].get<unsigned>(),
              all["engine_build"].get<std::string>().c_str(), a.runs, a.choice.name.c_str(), a.test.c_str(),
              all["accelerator"].dump().c_str());
  studyScenes(a, std::move(all), benchScene, printScene);
}

// The second tree of --versus: the first's arguments with the options
// given in the string applied on top.
void parseVersus(BenchArguments& a) {
  a.versus_accelerator = a.accelerator;
  CLI::App parser("--versus");
  addAcceleratorOptions(parser, a.versus_accelerator);
  try {
    parser.parse(a.versus, false);
  } catch (const CLI::ParseError& e) {
    throw std::invalid_argument("bench: --versus \"" + a.versus + "\": " + e.what());
  }
}

}  // namespace

void addBenchCommand(CLI::App& app) {
  auto a = std::make_shared<BenchArguments>();
  CLI::App* command = app.add_subcommand(
      "bench",
      "Trace the same images through a kdtrace tree (default: --accel quickest, the quickest trace measured) and "
      "through Embree, and compare");
  command->add_option("--scenes", a->scenes, "teapot, teapot-100k, teapot-1.6m, dragon, or OBJ/PLY files")
      ->capture_default_str();
  command->add_option("--systems", a->systems, "the systems to measure: kdtrace, embree")
      ->check(CLI::IsMember({"kdtrace", "embree"}))
      ->capture_default_str();
  command->add_option("--modes", a->modes, "the rays to trace: single, packet4, packet8")
      ->check(CLI::IsMember({"single", "packet4", "packet8"}))
      ->capture_default_str();
  command->add_option("--dragon", a->dragon, "the Stanford dragon (scripts/bench fetches it)")->capture_default_str();
  command->add_option("--threads", a->threads, "thread counts to measure")->check(CLI::Range(1, 256))->capture_default_str();
  command->add_option("--runs", a->runs, "images per system; the median is reported")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  command->add_option("--json", a->json, "also write the results as JSON");
  CLI::Option* scaling = command->add_option(
      "--scaling", a->scaling, "instead: the scaling study (teapots of 1,000 to 1.6 million triangles) as CSV");
  command->add_option("--scaling-up-to", a->scaling_up_to,
                      "with --scaling: only the teapots of at most this many triangles (992, 2,256, 6,320, 25,440, "
                      "102,080, 408,960, 1,637,120)")
      ->check(CLI::PositiveNumber)
      ->needs(scaling);
  command->add_option("--versus", a->versus,
                      "instead: compare the bench's tree with one of these k-d tree options applied on top (one "
                      "string, e.g. \"--intersection-cost 0.5\"), image by image in turns, one thread");
  command->add_flag("--by-kind", a->by_kind,
                    "instead: each image split by kind of ray (single primary rays missing the scene's box, "
                    "missing inside it, hitting; shadow rays reaching the light, occluded; primary and shadow "
                    "packets of the --modes), each kind timed apart, one thread, with kdtrace's steps (of them the "
                    "clusters' blocks of leaf boxes), leaves and tests per single ray");
  command->add_option("--test", a->test,
                      "the engine's ray/triangle test: moller-trumbore (the one the leaf blocks use) or optimized "
                      "(the course's)")
      ->check(CLI::IsMember({"moller-trumbore", "optimized"}))
      ->capture_default_str();
  addAcceleratorOptions(*command, a->accelerator);
  setAction(command, [a] {
    a->choice = finishChoice(a->accelerator);
    if (int(!a->versus.empty()) + int(!a->scaling.empty()) + int(a->by_kind) > 1)
      throw std::invalid_argument("bench: --scaling, --versus and --by-kind are three studies; give one");
    if (!a->versus.empty()) parseVersus(*a);
    if (a->choice.isBruteForce()) throw std::invalid_argument("bench: --accel brute is not a k-d tree; use classic, fast, quickest or kd");
    run(*a);
  });
}

}  // namespace kdtrace
