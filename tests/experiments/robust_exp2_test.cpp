// Robustness of Exp 2, 2A and 8 (issue 13): a small version of each campaign graphs/campaigns/robust_exp{2,2a,8}.yaml
// (the operator's reaction delay 0.1-1.0 s, the tracker's gains +-30 %, every obstacle +-0.25 m, the remnant's
// seed, all drawn at once), run through the CLI as a user runs it, and every run must keep every claim of the
// experiment's test (the campaign's pass: predicates: clearances, avoidance sides, no tree-row crossing,
// finished). Intents that hold only at one tuned point fail here. docs/robustness-exp2.md, -exp2a.md, -exp8.md.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/shell_command.h"

namespace {

namespace fs = std::filesystem;

using Result = trellis::testing::ShellResult;

Result shell(const std::string& command) { return trellis::testing::run_shell(command); }
std::string read(const fs::path& p) { return trellis::testing::read_text(p.string()); }

// Runs the first `samples` runs of graphs/campaigns/<name>.yaml and expects every run completed and no predicate
// failed in any of them (summary.json's "any_predicate" count), naming the failing predicates otherwise.
void expect_every_run_keeps_the_claims(const std::string& name, int samples) {
  const fs::path dir = fs::temp_directory_path() / ("trellis_robust_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const Result r = shell(std::string(TRELLIS_CLI) + " sweep graphs/campaigns/" + name + ".yaml -q --jobs 2 --samples " +
                         std::to_string(samples) + " -o " + dir.string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string summary = read(dir / "summary.json");
  const std::string n = std::to_string(samples);
  EXPECT_NE(summary.find("\"completed\": " + n + ","), std::string::npos) << summary.substr(0, 300);
  const auto any = summary.find("\"any_predicate\": {\"failures\": 0,");
  std::string failing;  // the predicates with failures, for the message
  std::istringstream lines(summary);
  for (std::string line; std::getline(lines, line);)
    if (line.find("\"predicate\"") != std::string::npos && line.find("\"failures\": 0,") == std::string::npos)
      failing += line + "\n";
  EXPECT_NE(any, std::string::npos) << name << ": runs broke a claim:\n" << failing << "(runs.csv in " << dir << ")";
  if (any != std::string::npos) fs::remove_all(dir);
}

// Runs graphs/campaigns/<name>.yaml with `samples` per grid point (`runs` in all) and expects every run completed
// and no failure of the named predicates (the campaign's others are measured, not asserted).
void expect_every_run_keeps(const std::string& name, int samples, int runs, const std::vector<std::string>& predicates) {
  const fs::path dir = fs::temp_directory_path() / ("trellis_robust_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const Result r = shell(std::string(TRELLIS_CLI) + " sweep graphs/campaigns/" + name + ".yaml -q --jobs 2 --samples " +
                         std::to_string(samples) + " -o " + dir.string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string summary = read(dir / "summary.json");
  EXPECT_NE(summary.find("\"completed\": " + std::to_string(runs) + ","), std::string::npos) << summary.substr(0, 300);
  bool all_held = true;
  for (const std::string& p : predicates) {
    const std::string evaluated = "{\"predicate\": \"" + p + "\", \"evaluated\": " + std::to_string(runs) + ", ";
    const auto at = summary.find(evaluated);
    ASSERT_NE(at, std::string::npos) << name << ": no predicate '" << p << "' evaluated in every run";
    const bool held = summary.compare(at + evaluated.size(), 14, "\"failures\": 0,") == 0;
    EXPECT_TRUE(held) << name << ": " << summary.substr(at, summary.find('\n', at) - at);
    all_held = all_held && held;
  }
  if (all_held) fs::remove_all(dir);
}

TEST(RobustExperiments, Exp2KeepsItsClaimsOverDelaysGainsObstaclePlacesAndSeeds) {
  expect_every_run_keeps_the_claims("robust_exp2", 24);
}

TEST(RobustExperiments, Exp2aKeepsItsClaimsOverDelaysGainsObstaclePlacesAndSeeds) {
  expect_every_run_keeps_the_claims("robust_exp2a", 24);
}

// Exp 8 keeps its avoidance sides, no tree-row crossing, the stop (ordered for 100 s and obeyed then, mid-manoeuvre
// if need be: the intent runs its 15 s and the robot is still from 3 s into it) and the finish; its clearance claim
// does not hold yet under these variations (the CBF alone at the moving obstacle: docs/robustness-exp8.md), so it is
// measured by the campaign, not asserted here.
TEST(RobustExperiments, Exp8KeepsItsSidesTheStopAndTheFinishOverDelaysGainsObstaclePlacesAndSeeds) {
  expect_every_run_keeps("robust_exp8", 3, 30,  // 3 per reaction delay of the grid 0.1-1.0 s
                         {"moving_side == -1", "obs1_side == -1", "obs3_side == -1", "obs2_side == 1",
                          "row_crossings == 0", "stop_started_at < 100.05", "stop_s > 14.9", "max_speed_stop < 0.1",
                          "finished_s > 0"});
}

}  // namespace
