// The kdtrace command as a user runs it.

#include "accel/kd/kd_options.h"
#include "support/run_command.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace kdtrace {
namespace {

using test_support::CommandResult;
using test_support::readFile;
using test_support::runCommand;

const std::string kKdtrace = KDTRACE_BINARY;

class KdtraceCommand : public ::testing::Test {
protected:
  std::string directory = test_support::makeTemporaryDirectory();
  CommandResult run(const std::string& arguments) { return runCommand(kKdtrace + " " + arguments, directory); }
  nlohmann::json json(const std::string& name) { return nlohmann::json::parse(readFile(directory + "/" + name)); }

  // The statistics of the course image as the bench's tree renders it
  // (--test moller-trumbore, two threads) with `options` and `option` set
  // to `off`, then to `on`: the two rungs whose counts a test pins.
  std::pair<nlohmann::json, nlohmann::json> twoRungs(const std::string& options, const std::string& option,
                                                      const std::string& off, const std::string& on) {
    const auto rung = [&](const std::string& value) {
      CommandResult result = run("render --accel quickest --test moller-trumbore --threads 2 " + options + " " + option +
                                 " " + value + " --stats-json rung.json");
      EXPECT_EQ(result.exit_code, 0) << result.err;
      return json("rung.json");
    };
    return {rung(off), rung(on)};
  }
};

TEST_F(KdtraceCommand, RendersTheBuiltInTeapotByDefault) {
  CommandResult result = run("render");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(readFile(directory + "/kdtrace.png").substr(1, 3), "PNG");
  for (const char* row : {"built-in teapot, N = 10", "6,320", "256 x 256, course camera", "primary rays         65,536",
                          "hits", "occluded", "intersection tests", "traversal steps", "trace time", "build time"})
    EXPECT_NE(result.err.find(row), std::string::npos) << row << "\n" << result.err;
}

TEST_F(KdtraceCommand, WritesEveryFigureAsJson) {
  CommandResult result = run("render --accel kd --split sah --straddle both --bounds tight --traversal ordered "
                             "--leaf-size 2 --max-depth 30 --intersection-cost 5 --empty-bonus 0.3 "
                             "--width 64 --height 48 --stats-json s.json --repeat 3");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  nlohmann::json s = json("s.json");
  for (const char* key : {"triangles", "primary_rays", "shadow_rays", "hits", "occluded", "intersection_tests",
                          "intersections_found", "traversal_steps", "leaves_visited", "build_seconds",
                          "trace_seconds", "nodes", "leaves", "max_depth", "tree_bytes", "accelerator"})
    EXPECT_TRUE(s.contains(key)) << key;
  EXPECT_EQ(s["primary_rays"], 64 * 48);
  EXPECT_EQ(s["repeats"], 3);
  const nlohmann::json& a = s["accelerator"];
  EXPECT_EQ(a["split"], "sah");
  EXPECT_EQ(a["straddle"], "both");
  EXPECT_EQ(a["bounds"], "tight");
  EXPECT_EQ(a["traversal"], "ordered");
  EXPECT_EQ(a["leaf_size"], 2);
  EXPECT_EQ(a["max_depth"], 30);
  EXPECT_FLOAT_EQ(a["intersection_cost"].get<float>(), 5.0f);
  EXPECT_FLOAT_EQ(a["empty_bonus"].get<float>(), 0.3f);
  EXPECT_LE(s["max_depth"].get<int>(), 30);
}

// The engine's classic tree does exactly the classic program's work for the
// primary rays: the classic program (built without fused multiply-adds, as
// the engine is) gives primary tests = its k-d tree build's tests minus the
// shadow rays' tests, which its brute-force build counts the same.
TEST_F(KdtraceCommand, ClassicPresetCountsTheClassicProgramsPrimaryTests) {
  const std::string teapot = KDTRACE_SOURCE_DIR "/classic/teapot.obj";
  auto classic_tests = [&](const std::string& variant) {
    CommandResult r = runCommand(std::string(CLASSIC_BINARY_DIR) + "/classic_" + variant + " --no_ppm --file " + teapot, directory);
    std::smatch m;
    EXPECT_TRUE(std::regex_search(r.err, m, std::regex("intersection tests: ([0-9]+)"))) << r.err;
    return std::stoull(m[1]);
  };
  unsigned long long shadow = classic_tests("bruteforce_unfused") - 65536ull * 6320;
  unsigned long long primary = classic_tests("kdtree_unfused") - shadow;
  CommandResult result = run("render " + teapot + " --camera course --accel classic --stats-json s.json");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(json("s.json")["primary_intersection_tests"].get<unsigned long long>(), primary);
}

TEST_F(KdtraceCommand, WritesHeatmapsWithTheirScale) {
  CommandResult result = run("render --width 50 --height 40 --heatmap steps heat.png -o image.ppm");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  std::string png = readFile(directory + "/heat.png");
  ASSERT_GT(png.size(), 24u);
  auto word = [&](std::size_t at) {
    return (unsigned(std::uint8_t(png[at])) << 24) | (unsigned(std::uint8_t(png[at + 1])) << 16) |
           (unsigned(std::uint8_t(png[at + 2])) << 8) | unsigned(std::uint8_t(png[at + 3]));
  };
  EXPECT_EQ(word(16), 50u);       // PNG width
  EXPECT_EQ(word(20), 40u + 14);  // PNG height: the render and the scale
  EXPECT_EQ(readFile(directory + "/image.ppm").substr(0, 9), "P6\n50 40\n");
}

TEST_F(KdtraceCommand, WritesBmp) {
  ASSERT_EQ(run("render --width 8 --height 8 -o image.bmp").exit_code, 0);
  EXPECT_EQ(readFile(directory + "/image.bmp").substr(0, 2), "BM");
}

TEST_F(KdtraceCommand, RendersFilesWithTheAutomaticCamera) {
  std::ofstream(directory + "/tri.obj") << "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3\n";
  CommandResult result = run("render tri.obj --width 32 --height 32 --stats-json s.json --accel brute");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  nlohmann::json s = json("s.json");
  EXPECT_EQ(s["camera"], "auto");
  EXPECT_GT(s["hits"].get<int>(), 32 * 32 / 8);  // the triangle fills a good part of the frame
}

TEST_F(KdtraceCommand, BadInputFailsWithOneLineAndNoImage) {
  std::ofstream(directory + "/bad.obj") << "v 0 0 0\nv 1 0 0\nf 1 2 3\n";
  const std::pair<std::string, std::string> cases[] = {
      {"render bad.obj", "kdtrace: bad.obj:3: vertex index 3 is out of range (1..2)\n"},
      {"render missing.ply", "kdtrace: missing.ply: cannot open the file\n"},
      {"render -o image.gif", "kdtrace: image.gif: unknown image format (expected .png, .ppm or .bmp)\n"},
  };
  for (const auto& [arguments, message] : cases) {
    CommandResult result = run(arguments);
    EXPECT_EQ(result.exit_code, 1) << arguments;
    EXPECT_EQ(result.err, message);
    EXPECT_FALSE(test_support::fileExists(directory + "/kdtrace.png"));
  }
  for (const char* arguments : {"render --width 0", "render --accel bvh", "render --split median", "render --heatmap x y.png",
                                "render --repeat -1", "render --accel classic --leaf-clusters 8",
                                "render --leaf-clusters 33",
                                "render --accel quickest --leaf-clusters 0 --packet-clusters 8",
                                "render --packet-clusters 2",
                                "render --accel quickest --leaf-clusters 0 --packet-clusters 0 "
                                "--occlusion-packet-clusters 4",
                                "render --occlusion-packet-clusters 2",
                                "render --accel quickest --leaf-clusters 0 --ropes 1",
                                "render --ropes 2", "render --accel quickest --leaf-clusters 0 --cluster-groups 8",
                                "render --accel quickest --cluster-groups 33", "frobnicate"}) {
    CommandResult result = run(arguments);
    EXPECT_NE(result.exit_code, 0) << arguments;
    EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
    EXPECT_EQ(result.err.rfind("kdtrace: ", 0), 0u) << result.err;
    EXPECT_FALSE(test_support::fileExists(directory + "/kdtrace.png")) << arguments;
  }
}

// The benchmark on the small teapot, two runs: it traces the course's image
// (Embree beside it when the build found Embree) and writes its figures,
// run by run beside the core and cache probes timed before each run.
TEST_F(KdtraceCommand, BenchReportsEverySystemsFigures) {
  CommandResult result = run("bench --scenes teapot --runs 2 --threads 1 2 --json bench.json");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  nlohmann::json bench = json("bench.json");
  ASSERT_EQ(bench["scenes"].size(), 1u);
  const nlohmann::json& scene = bench["scenes"][0];
  EXPECT_EQ(scene["triangles"], 6320);
  ASSERT_EQ(scene["core_probe_ns"].size(), 2u);  // a run's probes, one per core
  ASSERT_EQ(scene["cache_probe_ns"].size(), 2u);
  EXPECT_GE(scene["quietest_runs"].get<int>(), 1);
  EXPECT_LE(scene["quietest_runs"].get<int>(), 2);
  for (int run = 0; run < 2; ++run) {
    const nlohmann::json& arithmetic = scene["core_probe_ns"][run];
    EXPECT_GE(arithmetic.size(), 1u);
    EXPECT_LE(arithmetic.size(), std::max(1u, std::thread::hardware_concurrency()));
    EXPECT_EQ(scene["cache_probe_ns"][run].size(), arithmetic.size());  // the same cores
    for (const auto& probe : arithmetic) {
      EXPECT_GT(probe.get<double>(), 0.01);  // half a million rounds of four chains take some time
      EXPECT_LT(probe.get<double>(), 1000);
    }
    for (const auto& probe : scene["cache_probe_ns"][run]) {
      EXPECT_GT(probe.get<double>(), 0.1);  // a load that waits for the one before, at least a cycle
      EXPECT_LT(probe.get<double>(), 10000);
    }
  }
  EXPECT_NE(result.out.find("core probe before the runs, ns a round"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("cache probe before the runs, ns a load"), std::string::npos) << result.out;
  EXPECT_GE(scene["alike_core_runs"].get<int>(), 0);
  EXPECT_LE(scene["alike_core_runs"].get<int>(), 2);
  EXPECT_NE(result.out.find("speed-up: the median of the runs' one-thread image time"), std::string::npos)
      << result.out;
  const auto row = [&](const nlohmann::json& of, int threads) -> const nlohmann::json& {
    for (const auto& r : scene["results"])
      if (r["system"] == of["system"] && r["mode"] == of["mode"] && r["threads"] == threads) return r;
    ADD_FAILURE() << "no " << threads << "-thread row for " << of;
    return of;
  };
  int engine_rows = 0;
  for (const auto& r : scene["results"]) {
    // A two-thread row's speed-up: its runs against the one-thread row's,
    // run by run (the median of two runs, their mean).
    if (r["threads"] == 1) {
      EXPECT_FALSE(r.contains("speedup_over_one_thread")) << r;
    } else {
      const std::vector<double> one = row(r, 1)["trace_ms_runs"].get<std::vector<double>>();
      const std::vector<double> two = r["trace_ms_runs"].get<std::vector<double>>();
      ASSERT_EQ(one.size(), 2u);
      ASSERT_EQ(two.size(), 2u);
      EXPECT_NEAR(r["speedup_over_one_thread"].get<double>(), (one[0] / two[0] + one[1] / two[1]) / 2, 1e-9);
      EXPECT_EQ(r.contains("speedup_over_one_thread_alike_cores"), scene["alike_core_runs"].get<int>() > 0) << r;
    }
    for (const char* key : {"system", "mode", "threads", "build_seconds", "trace_ms", "trace_ms_least", "trace_ms_most",
                            "trace_ms_runs", "mrays_per_second", "hits", "occluded"})
      EXPECT_TRUE(r.contains(key)) << key;
    const std::vector<double> runs = r["trace_ms_runs"].get<std::vector<double>>();
    ASSERT_EQ(runs.size(), 2u);
    EXPECT_EQ(r["trace_ms_least"].get<double>(), std::min(runs[0], runs[1]));
    EXPECT_EQ(r["trace_ms_most"].get<double>(), std::max(runs[0], runs[1]));
    EXPECT_LE(r["trace_ms_least"].get<double>(), r["trace_ms"].get<double>());
    EXPECT_GE(r["trace_ms_most"].get<double>(), r["trace_ms"].get<double>());
    if (r["system"] != "kdtrace") continue;
    ++engine_rows;
    EXPECT_NEAR(r["hits"].get<double>(), 17367, 10);
    EXPECT_NEAR(r["occluded"].get<double>(), 977, 10);
    if (!bench["embree"].is_null()) {
      EXPECT_TRUE(r.contains("ratio_to_embree"));
      // The runs on the quietest machine: the run of the least probe at least.
      EXPECT_GT(r["ratio_to_embree_quietest"].get<double>(), 0);
    }
  }
  EXPECT_EQ(engine_rows, 6);  // single rays, 4- and 8-wide packets, 1 and 2 threads
  // Both structures' memory: the tree's, and Embree's as its memory
  // monitor counts it (some tens of bytes a triangle).
  EXPECT_GT(scene["tree_bytes_per_triangle"].get<double>(), 20);
  if (!bench["embree"].is_null()) {
    EXPECT_GT(scene["embree_bytes_per_triangle"].get<double>(), 20);
    EXPECT_LT(scene["embree_bytes_per_triangle"].get<double>(), 500);
    EXPECT_NE(result.out.find("Embree's BVH"), std::string::npos) << result.out;
  }
  EXPECT_NE(result.out.find("teapot: 6320 triangles"), std::string::npos) << result.out;
  // By default the quickest tree: fast without its refinement beyond the
  // greedy SAH, with a larger empty bonus and leaf blocks of eight, a
  // block's test costed as two steps on the small teapot and the shadow
  // rays' origins weighed in, tested by Möller-Trumbore.
  EXPECT_EQ(bench["accelerator"]["name"], "quickest");
  EXPECT_FLOAT_EQ(bench["accelerator"]["termination_factor"].get<float>(), 1.0f);
  EXPECT_FLOAT_EQ(bench["accelerator"]["origin_weight"].get<float>(), 0.5f);
  EXPECT_EQ(bench["accelerator"]["extra_depth"], 0);
  EXPECT_FLOAT_EQ(bench["accelerator"]["empty_bonus"].get<float>(), 0.3f);
  EXPECT_EQ(bench["accelerator"]["leaf_block_width"], 8);
  EXPECT_EQ(bench["accelerator"]["binned_above"], 1024);
  EXPECT_FLOAT_EQ(bench["accelerator"]["intersection_cost"].get<float>(), 2.0f);
  EXPECT_FLOAT_EQ(scene["intersection_cost"].get<float>(), 2.0f);
  EXPECT_EQ(bench["test"], "moller-trumbore");
  // The processor named with its family, model and vector instructions
  // (a virtual machine's name may not tell its generation).
  const std::string cpu = bench["cpu"];
  EXPECT_NE(cpu.find(" (family "), std::string::npos) << cpu;
  EXPECT_NE(cpu.find(", model "), std::string::npos) << cpu;
  EXPECT_TRUE(cpu.find("AVX") != std::string::npos || cpu.find("SSE") != std::string::npos) << cpu;
  // And what the engine was built for.
  const std::string build = bench["engine_build"];
  EXPECT_EQ(build.rfind("-march=", 0), 0u) << build;
  EXPECT_NE(build.find("AVX"), std::string::npos) << build;
}

// The quickest tree is a preset of render's too, its costs the scene's.
TEST_F(KdtraceCommand, RendersWithTheQuickestTree) {
  CommandResult small = run("render --accel quickest --test moller-trumbore --stats-json s.json");
  ASSERT_EQ(small.exit_code, 0) << small.err;
  const nlohmann::json a = json("s.json")["accelerator"];
  EXPECT_EQ(a["name"], "quickest");
  EXPECT_EQ(a["leaf_block_width"], 8);
  EXPECT_EQ(a["binned_above"], 1024);
  EXPECT_EQ(a["leaf_cluster_size"], 32);
  EXPECT_FLOAT_EQ(a["intersection_cost"].get<float>(), 2.0f);
  EXPECT_EQ(json("s.json")["hits"], 17367);
  EXPECT_FLOAT_EQ(quickestOptions(kQuickestSmallScene - 1).intersection_cost, 2.0f);
  EXPECT_FLOAT_EQ(quickestOptions(kQuickestSmallScene).intersection_cost, 1.0f);
  EXPECT_FLOAT_EQ(quickestOptions(kQuickestLargeScene - 1).intersection_cost, 1.0f);
  EXPECT_FLOAT_EQ(quickestOptions(kQuickestLargeScene).intersection_cost, 0.5f);
  CommandResult large = run("render --accel quickest --test moller-trumbore --tess 91 --width 32 --height 32 "
                            "--stats-json l.json");
  ASSERT_EQ(large.exit_code, 0) << large.err;
  EXPECT_GE(json("l.json")["triangles"].get<std::size_t>(), kQuickestLargeScene);
  EXPECT_FLOAT_EQ(json("l.json")["accelerator"]["intersection_cost"].get<float>(), 0.5f);
  // Any-hit packets of four search the clusters ray by ray from 2^16
  // triangles on, nearest-hit ones from 2^18, all packets of eight from
  // 2^20, where the preset has clusters.
  EXPECT_EQ(a["packet_cluster_width"], 0);
  EXPECT_EQ(a["occlusion_packet_cluster_width"], 0);
  EXPECT_EQ(json("l.json")["accelerator"]["packet_cluster_width"], 4);
  EXPECT_EQ(json("l.json")["accelerator"]["occlusion_packet_cluster_width"], 4);
  const auto widths = [](std::size_t triangles) {
    const KdTreeOptions options = quickestOptions(triangles);
    return std::make_pair(options.packet_cluster_width, options.occlusion_packet_cluster_width);
  };
  EXPECT_EQ(widths(kQuickestClusterOcclusionPackets4 - 1), std::make_pair(0u, 0u));
  EXPECT_EQ(widths(kQuickestClusterOcclusionPackets4), std::make_pair(0u, 4u));
  EXPECT_EQ(widths(kQuickestClusterNearestPackets4 - 1), std::make_pair(0u, 4u));
  EXPECT_EQ(widths(kQuickestClusterNearestPackets4), std::make_pair(4u, 4u));
  EXPECT_EQ(widths(kQuickestClusterPackets8 - 1), std::make_pair(4u, 4u));
  EXPECT_EQ(widths(kQuickestClusterPackets8), std::make_pair(8u, 8u));
  CommandResult huge = run("render --accel quickest --test moller-trumbore --tess 129 --width 16 --height 16 "
                           "--leaf-clusters 0 --stats-json h.json");
  ASSERT_EQ(huge.exit_code, 0) << huge.err;
  EXPECT_GE(json("h.json")["triangles"].get<std::size_t>(), kQuickestClusterPackets8);
  EXPECT_EQ(json("h.json")["accelerator"]["packet_cluster_width"], 0);  // no clusters to search
  EXPECT_EQ(json("h.json")["accelerator"]["occlusion_packet_cluster_width"], 0);
}

// The course teapot's counts under the quickest preset's refinements, as
// the tests below switch them on. The Möller-Trumbore test fuses its
// products where the processor can (simd_lanes.h): a few rays then meet
// their triangles at other t, and end their walks elsewhere.
struct CourseTeapotCounts {
  long steps_without_clusters, tests_without_clusters, leaves_without_clusters;
  long steps_with_clusters, tests_with_clusters, leaves_with_clusters, box_blocks_with_clusters;
  long steps_with_ropes;
  long steps_with_slabs, tests_with_slabs;
  long steps_with_groups, tests_with_groups, box_blocks_with_groups;
};
#if defined(__FMA__)
constexpr CourseTeapotCounts kCourseTeapot{856576, 659319, 48928, 577999, 658703, 48843,
                                           198601, 499063, 425202, 654598, 327630, 654598, 253651};
#else
constexpr CourseTeapotCounts kCourseTeapot{856604, 659386, 48934, 578004, 658770, 48849,
                                           198604, 499076, 425215, 654665, 327633, 654665, 253654};
#endif

// Leaf clusters take single rays through the course's teapot in a third
// fewer steps (a block of eight boxes counts as one) to the same answers,
// passing over some leaves the steps visited. The counts are the same
// whatever the threads, and change only when the tree does.
TEST_F(KdtraceCommand, LeafClustersTakeSingleRaysInFewerSteps) {
  const auto [without, with] = twoRungs("--cluster-groups 0 --diagonal-slabs 0 --ropes 0", "--leaf-clusters", "0", "32");
  EXPECT_EQ(with["hits"], without["hits"]);
  EXPECT_EQ(with["occluded"], without["occluded"]);
  EXPECT_EQ(with["nodes"], without["nodes"]);
  EXPECT_EQ(without["traversal_steps"], kCourseTeapot.steps_without_clusters);
  EXPECT_EQ(with["traversal_steps"], kCourseTeapot.steps_with_clusters);
  EXPECT_EQ(without["intersection_tests"], kCourseTeapot.tests_without_clusters);
  EXPECT_EQ(with["intersection_tests"], kCourseTeapot.tests_with_clusters);
  EXPECT_EQ(without["leaves_visited"], kCourseTeapot.leaves_without_clusters);
  EXPECT_EQ(with["leaves_visited"], kCourseTeapot.leaves_with_clusters);
  // Of the steps with clusters, the blocks of leaf boxes they test.
  EXPECT_EQ(without["cluster_box_blocks"], 0);
  EXPECT_EQ(with["cluster_box_blocks"], kCourseTeapot.box_blocks_with_clusters);
  EXPECT_GT(with["tree_bytes"], without["tree_bytes"]);
  EXPECT_EQ(without["leaf_clusters"], 0);
  EXPECT_EQ(without["cluster_nodes"], 0);
  EXPECT_GT(with["leaf_clusters"], 10);
  EXPECT_LT(with["cluster_nodes"], with["nodes"]);
}

// Ropes (the quickest preset's) take the shadow rays from the cluster of
// their primary ray's hit: on the course's teapot the same answers, tests
// and leaves, and the primary rays' steps, in fewer steps for the shadow
// rays. The counts are the same whatever the threads.
TEST_F(KdtraceCommand, RopesTakeShadowRaysInFewerSteps) {
  const auto [without, with] = twoRungs("--cluster-groups 0 --diagonal-slabs 0", "--ropes", "0", "1");
  EXPECT_EQ(with["accelerator"]["cluster_ropes"], true);
  EXPECT_EQ(without["accelerator"]["cluster_ropes"], false);
  for (const char* key : {"hits", "occluded", "intersection_tests", "leaves_visited"})
    EXPECT_EQ(with[key], without[key]) << key;
  EXPECT_EQ(with["primary_traversal_steps"], without["primary_traversal_steps"]);
  EXPECT_EQ(without["traversal_steps"], kCourseTeapot.steps_with_clusters);
  EXPECT_EQ(with["traversal_steps"], kCourseTeapot.steps_with_ropes);
  EXPECT_GT(with["tree_bytes"], without["tree_bytes"]);
}

// The face diagonals' slabs (the quickest preset's) spare the primary rays
// that enter the course teapot's box and miss them the walk through the
// tree: the same answers, the same shadow rays' counts, fewer primary steps,
// tests and leaves. The counts are the same whatever the threads.
TEST_F(KdtraceCommand, DiagonalSlabsTakePrimaryRaysInFewerSteps) {
  const auto [without, with] = twoRungs("--cluster-groups 0", "--diagonal-slabs", "0", "1");
  EXPECT_EQ(with["accelerator"]["diagonal_slabs"], true);
  EXPECT_EQ(without["accelerator"]["diagonal_slabs"], false);
  for (const char* key : {"hits", "occluded", "nodes", "tree_bytes"}) EXPECT_EQ(with[key], without[key]) << key;
  const auto shadow = [](const nlohmann::json& j, const char* key, const char* primary_key) {
    return j[key].get<long>() - j[primary_key].get<long>();
  };
  EXPECT_EQ(shadow(with, "traversal_steps", "primary_traversal_steps"),
            shadow(without, "traversal_steps", "primary_traversal_steps"));
  EXPECT_EQ(shadow(with, "intersection_tests", "primary_intersection_tests"),
            shadow(without, "intersection_tests", "primary_intersection_tests"));
  EXPECT_EQ(without["traversal_steps"], kCourseTeapot.steps_with_ropes);
  EXPECT_EQ(with["traversal_steps"], kCourseTeapot.steps_with_slabs);
  EXPECT_EQ(without["intersection_tests"], kCourseTeapot.tests_with_clusters);
  EXPECT_EQ(with["intersection_tests"], kCourseTeapot.tests_with_slabs);
  EXPECT_LT(with["leaves_visited"], without["leaves_visited"]);
}

// Cluster groups (the quickest preset's) take single rays through the
// course's teapot in a quarter fewer steps (a block of eight clusters'
// boxes counts as one) to the same answers. The counts are the same
// whatever the threads.
TEST_F(KdtraceCommand, ClusterGroupsTakeSingleRaysInFewerSteps) {
  const auto [without, with] = twoRungs("", "--cluster-groups", "0", "16");
  EXPECT_EQ(with["accelerator"]["cluster_group_size"], 16);
  EXPECT_EQ(without["accelerator"]["cluster_group_size"], 0);
  for (const char* key : {"hits", "occluded", "nodes", "leaf_clusters"}) EXPECT_EQ(with[key], without[key]) << key;
  EXPECT_EQ(without["cluster_groups"], 0);
  EXPECT_GT(with["cluster_groups"], 2);
  EXPECT_LT(with["cluster_nodes"], without["cluster_nodes"]);
  EXPECT_EQ(without["traversal_steps"], kCourseTeapot.steps_with_slabs);
  EXPECT_EQ(with["traversal_steps"], kCourseTeapot.steps_with_groups);
  EXPECT_EQ(without["intersection_tests"], kCourseTeapot.tests_with_slabs);
  EXPECT_EQ(with["intersection_tests"], kCourseTeapot.tests_with_groups);
  EXPECT_EQ(with["cluster_box_blocks"], kCourseTeapot.box_blocks_with_groups);
}

// From 2^19 triangles the bench's tree costs a block's test at half a step,
// unless --intersection-cost says otherwise, for every scene.
TEST_F(KdtraceCommand, BenchCostsBlocksAtHalfAStepOnLargeScenes) {
  CommandResult large = run("bench --scenes teapot-1.6m --runs 1 --threads 1 --systems kdtrace --modes single "
                            "--json bench.json");
  ASSERT_EQ(large.exit_code, 0) << large.err;
  EXPECT_FLOAT_EQ(json("bench.json")["scenes"][0]["intersection_cost"].get<float>(), 0.5f);
  EXPECT_NE(large.out.find("intersection cost 0.5"), std::string::npos) << large.out;
  CommandResult given = run("bench --scenes teapot --runs 1 --threads 1 --systems kdtrace --modes single "
                            "--intersection-cost 0.75 --json bench.json");
  ASSERT_EQ(given.exit_code, 0) << given.err;
  EXPECT_FLOAT_EQ(json("bench.json")["scenes"][0]["intersection_cost"].get<float>(), 0.75f);
}

// --versus traces the bench's tree and a second one in turns and reports
// each mode's median ratio; both trees give the same answers. Options it
// cannot parse are an error naming them.
TEST_F(KdtraceCommand, BenchComparesTwoTreesImageByImage) {
  CommandResult result = run("bench --scenes teapot --runs 2 --modes single packet8 --versus \"--intersection-cost 2\"");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("--versus \"--intersection-cost 2\""), std::string::npos) << result.out;
  const std::size_t rows = result.out.find("teapot (6320)");
  ASSERT_NE(rows, std::string::npos) << result.out;
  for (const char* mode : {" single ", " packet8 "})
    EXPECT_NE(result.out.find(mode, rows), std::string::npos) << mode << "\n" << result.out;
  EXPECT_EQ(result.out.find(" packet4 "), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("17367 / 17367"), std::string::npos) << result.out;
  CommandResult bad = run("bench --scenes teapot --runs 1 --versus \"--leaf-blocks 5\"");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("--versus \"--leaf-blocks 5\""), std::string::npos) << bad.err;
  CommandResult both = run("bench --versus \"--intersection-cost 2\" --scaling s.csv");
  EXPECT_NE(both.exit_code, 0);
  EXPECT_NE(both.err.find("are three studies"), std::string::npos) << both.err;
}

// The scaling study up to the teapot of 2,256 triangles, one run each: a
// row for each system and teapot (Embree's where the build found it),
// brute force building nothing, every figure positive and finite, and no
// part file left behind. --scaling-up-to alone is an error.
TEST_F(KdtraceCommand, ScalingStudyWritesARowPerSystemAndTeapot) {
  CommandResult result = run("bench --scaling s.csv --scaling-up-to 2500 --runs 1");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  std::istringstream csv(readFile(directory + "/s.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line,
            "system,triangles,build_seconds,trace_seconds_per_ray,core_probe_least_ns,core_probe_most_ns,"
            "cache_probe_least_ns,cache_probe_most_ns");
  std::map<std::string, std::vector<std::string>> teapots;  // by system
  while (std::getline(csv, line)) {
    std::istringstream row(line);
    std::string system, triangles, build, per_ray, least, most, cache_least, cache_most;
    std::getline(row, system, ',');
    std::getline(row, triangles, ',');
    std::getline(row, build, ',');
    std::getline(row, per_ray, ',');
    std::getline(row, least, ',');
    std::getline(row, most, ',');
    std::getline(row, cache_least, ',');
    std::getline(row, cache_most);
    teapots[system].push_back(triangles);
    EXPECT_TRUE(std::stod(per_ray) > 0 && std::isfinite(std::stod(per_ray))) << line;
    EXPECT_TRUE(std::stod(least) > 0.01 && std::stod(least) <= std::stod(most) && std::stod(most) < 1000) << line;
    EXPECT_TRUE(std::stod(cache_least) > 0.1 && std::stod(cache_least) <= std::stod(cache_most) &&
                std::stod(cache_most) < 10000)
        << line;
    if (system == "brute") EXPECT_EQ(std::stod(build), 0) << line;
    else EXPECT_TRUE(std::stod(build) > 0 && std::isfinite(std::stod(build))) << line;
  }
  const std::vector<std::string> both = {"992", "2256"};
  for (const char* system : {"brute", "classic", "kdtrace"}) EXPECT_EQ(teapots[system], both) << system;
  const bool with_embree = teapots.count("embree") > 0;
  if (with_embree) EXPECT_EQ(teapots["embree"], both);
  EXPECT_EQ(teapots.size(), with_embree ? 4u : 3u);
  EXPECT_FALSE(std::ifstream(directory + "/s.csv.part").good());
  CommandResult alone = run("bench --scaling-up-to 2500");
  EXPECT_NE(alone.exit_code, 0);
  EXPECT_NE(alone.err.find("--scaling-up-to requires --scaling"), std::string::npos) << alone.err;
}

// --by-kind splits the bench's image by kind of ray and traces each kind
// apart: the single rays' kinds add up to the image, every pixel's primary
// ray and a shadow ray per hit, and kdtrace's counts over them to the
// counts of the same image rendered with the same tree (the shadow rays
// traced right after their primaries, starting by their ropes as there);
// the packets' kinds are the image's packets and those with a hit.
TEST_F(KdtraceCommand, BenchByKindSplitsTheImagesRays) {
  CommandResult result = run("bench --scenes teapot --runs 1 --by-kind --json kinds.json");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("primary, misses inside it"), std::string::npos) << result.out;
  const nlohmann::json bench = json("kinds.json");
  const nlohmann::json& kinds = bench["scenes"][0]["kinds"];
  const char* names[] = {"primary, misses the box", "primary, misses inside it", "primary, hits",
                         "shadow, reaches the light", "shadow, occluded", "packets of 4, primary",
                         "packets of 4, shadow", "packets of 8, primary", "packets of 8, shadow"};
  ASSERT_EQ(kinds.size(), 9u);
  for (std::size_t k = 0; k < 9; ++k) {
    EXPECT_EQ(kinds[k]["kind"], names[k]);
    EXPECT_EQ(kinds[k].contains("embree_ns"), !bench["embree"].is_null()) << names[k];
    EXPECT_EQ(kinds[k].contains("steps"), k < 5) << names[k];  // counted for single rays
  }
  // The core and cache probes of each run of each group of kinds: the
  // single rays' and the two packet widths', one run each.
  EXPECT_EQ(bench["scenes"][0]["core_probe_ns"].size(), 3u);
  EXPECT_EQ(bench["scenes"][0]["cache_probe_ns"].size(), 3u);
  EXPECT_NE(result.out.find("core probe before the runs, ns a round"), std::string::npos) << result.out;
  // A kind the image has no rays of has no figures: a flat scene of one
  // triangle is hit by no ray.
  {
    std::ofstream flat(directory + "/flat.obj");
    flat << "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n";
  }
  CommandResult flat = run("bench --scenes flat.obj --runs 1 --by-kind --modes single --json flat.json");
  ASSERT_EQ(flat.exit_code, 0) << flat.err;
  const nlohmann::json flat_kinds = json("flat.json")["scenes"][0]["kinds"];
  ASSERT_EQ(flat_kinds.size(), 5u);
  EXPECT_EQ(flat_kinds[2]["rays"], 0);
  EXPECT_FALSE(flat_kinds[2].contains("kdtrace_ns"));
  EXPECT_NE(flat.out.find("primary, hits"), std::string::npos) << flat.out;
  std::uint64_t rays[5];
  double steps = 0, box_blocks = 0, tests = 0, leaves = 0, primary_steps = 0, primary_tests = 0;
  for (std::size_t k = 0; k < 5; ++k) {
    rays[k] = kinds[k]["rays"].get<std::uint64_t>();
    const double n = double(rays[k]);
    steps += kinds[k]["steps"].get<double>() * n;
    box_blocks += kinds[k]["box_blocks"].get<double>() * n;
    tests += kinds[k]["tests"].get<double>() * n;
    leaves += kinds[k]["leaves"].get<double>() * n;
    if (k == 2) primary_steps = steps, primary_tests = tests;  // the three primary kinds
    if (k < 3) EXPECT_GT(kinds[k]["kdtrace_ns"].get<double>(), 0) << names[k];
  }
  EXPECT_EQ(rays[0] + rays[1] + rays[2], 256u * 256u);
  EXPECT_EQ(rays[3] + rays[4], rays[2]);
  // A ray that misses the scene's box is answered by the box alone.
  EXPECT_EQ(kinds[0]["steps"].get<double>(), 0);
  EXPECT_EQ(kinds[0]["tests"].get<double>(), 0);
  // Every 2 x 2 and 2 x 4 block of the image is a packet; the shadow
  // packets are those with a hit, at least a hit's worth of them.
  EXPECT_EQ(kinds[5]["packets"], 256u * 256u / 4);
  EXPECT_EQ(kinds[7]["packets"], 256u * 256u / 8);
  for (std::size_t k : {6, 8}) {
    EXPECT_LE(kinds[k]["packets"].get<std::uint64_t>(), kinds[k - 1]["packets"].get<std::uint64_t>());
    EXPECT_GE(kinds[k]["packets"].get<std::uint64_t>() * (k == 6 ? 4 : 8), rays[2]);
  }
  CommandResult packets = run("bench --scenes teapot --runs 1 --by-kind --modes packet8 --json packets.json");
  ASSERT_EQ(packets.exit_code, 0) << packets.err;
  EXPECT_EQ(json("packets.json")["scenes"][0]["kinds"].size(), 2u);

  ASSERT_EQ(run("render --accel quickest --test moller-trumbore --stats-json s.json").exit_code, 0);
  const nlohmann::json image = json("s.json");
  EXPECT_EQ(rays[2], image["hits"].get<std::uint64_t>());
  EXPECT_EQ(rays[4], image["occluded"].get<std::uint64_t>());
  EXPECT_DOUBLE_EQ(std::round(primary_steps), image["primary_traversal_steps"].get<double>());
  EXPECT_DOUBLE_EQ(std::round(primary_tests), image["primary_intersection_tests"].get<double>());
  EXPECT_DOUBLE_EQ(std::round(steps), image["traversal_steps"].get<double>());
  EXPECT_DOUBLE_EQ(std::round(box_blocks), image["cluster_box_blocks"].get<double>());
  EXPECT_DOUBLE_EQ(std::round(tests), image["intersection_tests"].get<double>());
  EXPECT_DOUBLE_EQ(std::round(leaves), image["leaves_visited"].get<double>());
}

// --systems and --modes choose what is measured: one system's one kind of
// rays alone, as callgrind should count them.
TEST_F(KdtraceCommand, BenchMeasuresTheSystemsAndModesNamed) {
  CommandResult engine = run("bench --scenes teapot --runs 1 --threads 1 --systems kdtrace --modes single packet4 "
                             "--json bench.json");
  ASSERT_EQ(engine.exit_code, 0) << engine.err;
  const nlohmann::json scene = json("bench.json")["scenes"][0];
  ASSERT_EQ(scene["results"].size(), 2u);
  EXPECT_EQ(scene["results"][0]["mode"], "single");
  EXPECT_EQ(scene["results"][1]["mode"], "packet4");
  for (const auto& r : scene["results"]) {
    EXPECT_EQ(r["system"], "kdtrace");
    EXPECT_FALSE(r.contains("ratio_to_embree"));
  }
  EXPECT_TRUE(scene.contains("tree_bytes_per_triangle"));
  CommandResult embree = run("bench --scenes teapot --runs 1 --threads 1 --systems embree --modes packet8 "
                             "--json bench.json");
  if (json("bench.json")["embree"].is_null()) {
    EXPECT_NE(embree.exit_code, 0);
    EXPECT_NE(embree.err.find("without Embree"), std::string::npos) << embree.err;
  } else {
    ASSERT_EQ(embree.exit_code, 0) << embree.err;
    const nlohmann::json alone = json("bench.json")["scenes"][0];
    ASSERT_EQ(alone["results"].size(), 1u);
    EXPECT_EQ(alone["results"][0]["system"], "embree");
    EXPECT_FALSE(alone.contains("tree_bytes_per_triangle"));
  }
  EXPECT_NE(run("bench --scenes teapot --modes packet16").exit_code, 0);
  EXPECT_NE(run("bench --scenes teapot --systems optix").exit_code, 0);
}

TEST_F(KdtraceCommand, BenchTakesTheTreesOptionsButNotBruteForce) {
  CommandResult refined = run("bench --scenes teapot --runs 1 --threads 1 --termination-factor 1.3 --extra-depth 4 "
                              "--origin-weight 0 --json bench.json");
  ASSERT_EQ(refined.exit_code, 0) << refined.err;
  EXPECT_FLOAT_EQ(json("bench.json")["accelerator"]["termination_factor"].get<float>(), 1.3f);
  EXPECT_FLOAT_EQ(json("bench.json")["accelerator"]["origin_weight"].get<float>(), 0.0f);
  CommandResult course =
      run("bench --scenes teapot --runs 1 --threads 1 --test optimized --leaf-blocks 0 --json bench.json");
  ASSERT_EQ(course.exit_code, 0) << course.err;
  EXPECT_EQ(json("bench.json")["test"], "optimized");
  EXPECT_EQ(json("bench.json")["accelerator"]["leaf_block_width"], 0);
  CommandResult blocks = run("render --leaf-blocks 5");
  EXPECT_NE(blocks.exit_code, 0);
  CommandResult brute = run("bench --scenes teapot --accel brute");
  EXPECT_NE(brute.exit_code, 0);
  EXPECT_NE(brute.err.find("not a k-d tree"), std::string::npos) << brute.err;
}

TEST_F(KdtraceCommand, HelpDocumentsEveryOption) {
  CommandResult result = run("render --help");
  EXPECT_EQ(result.exit_code, 0);
  for (const char* option : {"--width", "--height", "--accel", "--split", "--straddle", "--bounds", "--traversal",
                             "--leaf-size", "--max-depth", "--traversal-cost", "--intersection-cost", "--empty-bonus",
                             "--camera", "--test", "--out", "--stats-json", "--repeat", "--heatmap", "--tess",
                             "--termination-factor", "--extra-depth", "--leaf-blocks", "--binned-above",
                             "--leaf-clusters", "--cluster-groups", "--packet-clusters", "--occlusion-packet-clusters",
                             "--ropes"})
    EXPECT_NE(result.out.find(option), std::string::npos) << option;
}

}  // namespace
}  // namespace kdtrace
