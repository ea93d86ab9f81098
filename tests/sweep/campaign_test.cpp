// Campaign files are checked like graphs: every problem before any run, at its file:line:column.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "apps/trellis/sweep/campaign.h"

namespace {

namespace fs = std::filesystem;
using trellis::GraphError;
using trellis::sweep::Campaign;
using trellis::sweep::load_campaign;

// Writes a campaign file (the base graph is exp7, shortened) and returns its path.
std::string campaign_file(const std::string& name, const std::string& body) {
  const fs::path dir = fs::temp_directory_path() / ("trellis_campaign_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / (name + ".yaml");
  const bool own_sets = body.rfind("set:", 0) == 0;
  std::ofstream(file) << "graph: " << fs::absolute("graphs/exp7.yaml").string() << "\n"
                      << (own_sets ? "" : "set: {clock.duration: 2}\n") << body;
  return file.string();
}

// The diagnostics of loading `body`, one per line.
std::string errors_of(const std::string& name, const std::string& body) {
  const std::string file = campaign_file(name, body);
  try {
    load_campaign(file);
  } catch (const GraphError& e) {
    std::string all;
    for (const auto& d : e.diagnostics()) all += d.str() + "\n";
    return all;
  }
  return "";
}

TEST(Campaign, AGoodFileLoadsWithItsDefaults) {
  const Campaign c = load_campaign(campaign_file("good", "samples: 3\nvary:\n  controller/cbf.K: {uniform: [0.8, 1.2]}\n"
                                                         "  controller/tracker/lyap.k_x: {range: [0.6, 1.0, 0.2]}\n"
                                                         "pass: ['row_crossings == 0']\n"));
  EXPECT_EQ(c.name, "good");
  EXPECT_EQ(c.run_count(), 9);  // 3 samples x 3 grid values (0.6, 0.8, 1.0: 'to' included)
  EXPECT_EQ(c.vary[1].distribution.values.size(), 3u);
  // Every declared metric of exp7, in its order; the predicate's is among them.
  ASSERT_FALSE(c.metrics.empty());
  EXPECT_EQ(c.metrics.front(), "max_abs_u");
  EXPECT_NE(std::find(c.metrics.begin(), c.metrics.end(), "row_crossings"), c.metrics.end());
  EXPECT_NE(c.fingerprint, 0u);
}

TEST(Campaign, AnUnknownPathIsRefusedAtItsKey) {
  const std::string e = errors_of("unknown_path", "vary:\n  controller/cbf.Kx: {uniform: [0.8, 1.2]}\n");
  EXPECT_NE(e.find("unknown_path.yaml:4:3: error: 'controller/cbf.Kx' = 1: "), std::string::npos) << e;
  const std::string block = errors_of("unknown_block", "vary:\n  nosuch.K: {grid: [1]}\n");
  EXPECT_NE(block.find("unknown_block.yaml:4:3: error: 'nosuch.K'"), std::string::npos) << block;
}

TEST(Campaign, AValueOutsideTheParametersRangeIsRefusedAtTheEndThatLeavesIt) {
  const std::string e = errors_of("range", "vary:\n  controller/tracker/lyap.k_x: {uniform: [-1, 3]}\n");
  EXPECT_NE(e.find("range.yaml:4:3: error: 'controller/tracker/lyap.k_x' = -1 (at the low end of its values)"), std::string::npos) << e;
  const std::string g = errors_of("grid_value", "vary:\n  controller/cbf.turn_side: {grid: [left, middle]}\n");
  EXPECT_NE(g.find("grid_value.yaml:4:3: error: 'controller/cbf.turn_side' = middle"), std::string::npos) << g;
}

TEST(Campaign, AnElementOfAListIsCheckedAtItsKeyWithoutTheFaultsThatFollow) {
  const std::string e = errors_of("elements", "set:\n  obstacles.scene: ''\n  obstacles.static: [{x: 10, y: 2.8, r_safe: 0.6}]\n"
                                              "vary:\n  obstacles.static[0].r_safe: {uniform: [-1, 1]}\n"
                                              "  operator.timeline[0].t_end: {uniform: [0, 1]}\n");
  EXPECT_NE(e.find("elements.yaml:6:3: error: 'obstacles.static[0].r_safe' = 0: block 'obstacles' (world.obstacles): "
                   "parameter 'static': row 0: r_safe = 0.000000 must be > 0"), std::string::npos) << e;
  EXPECT_NE(e.find("elements.yaml:7:3: error: 'operator.timeline[0].t_end' = 0.5: block 'operator' (hmi.scripted_operator): "
                   "parameter 'timeline' has 0 rows"), std::string::npos) << e;
  // Two faults, each said once: not again at the ends of the range, and not the unconnected inputs that follow.
  EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 2) << e;
}

TEST(Campaign, ImpossibleDistributionsAreRefused) {
  EXPECT_NE(errors_of("empty", "vary:\n  controller/cbf.K: {uniform: [2, 1]}\n").find("empty.yaml:4:31: error: uniform [2, 1] is empty"),
            std::string::npos);
  EXPECT_NE(errors_of("std", "vary:\n  controller/cbf.K: {normal: {mean: 1, std: 0}}\n").find("std.yaml:4:45: error: std must be > 0"),
            std::string::npos);
  const std::string narrow = errors_of("narrow", "vary:\n  controller/cbf.K: {normal: {mean: 1, std: 0.01, min: 2, max: 3}}\n");
  EXPECT_NE(narrow.find("narrow.yaml:4:30: error: normal(mean 1, std 0.01) has probability 0 inside [2, 3]"), std::string::npos) << narrow;
  EXPECT_NE(errors_of("kind", "vary:\n  controller/cbf.K: {gaussian: [1, 2]}\n").find("kind.yaml:4:22: error: unknown distribution 'gaussian'"),
            std::string::npos);
  EXPECT_NE(errors_of("relative", "vary:\n  controller/cbf.K: {relative_to: controller/cbf.C, offset: 1}\n")
                .find("relative.yaml:4:35: error: relative_to names a varied parameter listed above this one"),
            std::string::npos);
}

TEST(Campaign, BadPredicatesAndUnknownMetricsAreRefused) {
  const std::string syntax = errors_of("predicates", "pass:\n  - 'min_obstacle_clearance => 0'\n  - 'e_xy_rms < 1e400'\n");
  EXPECT_NE(syntax.find("predicates.yaml:4:5: error: a predicate is 'METRIC OP NUMBER'"), std::string::npos) << syntax;
  EXPECT_NE(syntax.find("predicates.yaml:5:5: error: a predicate is"), std::string::npos) << syntax;
  // Metric names are checked against the graph once the file itself is sound.
  const std::string e = errors_of("metrics", "pass:\n  - 'row_crossing == 0'\nmetrics: [e_xy_rmss]\n");
  EXPECT_NE(e.find("metrics.yaml:4:5: error: 'row_crossing' is not a metric of graph 'exp7' (did you mean 'row_crossings'"),
            std::string::npos) << e;
  EXPECT_NE(e.find("metrics.yaml:5:11: error: 'e_xy_rmss' is not a metric"), std::string::npos) << e;
}

TEST(Campaign, UnknownKeysAndBadSettingsAreRefused) {
  const std::string e = errors_of("keys", "sample: 3\nseed: -1\n");
  EXPECT_NE(e.find("keys.yaml:3:1: error: unknown key 'sample'"), std::string::npos) << e;
  EXPECT_NE(e.find("keys.yaml:4:7: error:"), std::string::npos) << e;
  const std::string grid = errors_of("huge", "samples: 1000000000\nvary:\n  controller/cbf.K: {range: [1, 2, 0.5]}\n"
                                             "  controller/cbf.C: {range: [0.1, 0.3, 0.1]}\n");
  EXPECT_NE(grid.find("more than 1000000000 runs"), std::string::npos) << grid;
}

TEST(Campaign, TheFixedOverridesAreCheckedAtTheirKeys) {
  const std::string file = campaign_file("set", "");
  std::ofstream(file, std::ios::app) << "vary: {controller/cbf.K: {grid: [1]}}\n";
  // A second set: map replaces nothing; this one writes a bad fixed value through the command line's options.
  try {
    load_campaign(file, {{}, {"controller/cbf.C=-3"}, 0});
    FAIL() << "a bad --set was accepted";
  } catch (const GraphError& e) {
    EXPECT_NE(std::string(e.diagnostics().front().str()).find("controller/cbf.C"), std::string::npos) << e.diagnostics().front().str();
  }
}

}  // namespace
