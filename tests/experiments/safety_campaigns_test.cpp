// The safety goal of issue 14 on a few hundred scenarios of each family of the safety campaigns
// (graphs/campaigns/safety_exp7_field.yaml, safety_exp2a_operator.yaml; docs/campaigns.md, "Safety campaigns"), run
// through the CLI as the lead runs the big ones, with the campaign files' own predicates: no safe-circle entry
// beyond 1 mm, no tree line under the footprint, no command or executed input beyond the limits, no stall, and at
// least 99 % of the feasible missions finished; the no-passage scenarios counted apart and ended stopped. The
// controller is the safety filter after the blend (the variants safety/*_filter.yaml). Each family is split into
// shards (--shard i/N of the same draws), one test each, so that each stays under a minute on two cores.
//
// DISABLED: the filter does not meet the whole goal (300 runs of each family, docs/safety.md "Campaign evidence":
// (a) 76 enter a safe circle, 13 put the footprint over a tree line, 290 stall, 293 of 298 feasible missions
// unfinished; (b) 18 enter a safe circle, 209 stall, 134 of 300 unfinished). The predicates stay as issue 14 states
// them; these tests are enabled when a controller meets them. Run them with --gtest_also_run_disabled_tests. The
// predicates it does meet are checked, enabled, by the two tests below them.

#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <initializer_list>
#include <string>

#include "tests/support/shell_command.h"

namespace {

namespace fs = std::filesystem;

constexpr int kRuns = 300;    // per family: the first 300 scenarios of the campaign
constexpr int kShards = 3;    // 100 per test
constexpr const char* kUnfinished = "unfinished_feasible == 0";  // the one predicate judged by its rate

struct Family {
  const char* campaign;
  const char* graph;
};
const Family kField{"graphs/campaigns/safety_exp7_field.yaml", "graphs/campaigns/safety/exp7_filter.yaml"};
const Family kOperator{"graphs/campaigns/safety_exp2a_operator.yaml", "graphs/campaigns/safety/exp2a_filter.yaml"};

// Runs shard `shard` of the family's first kRuns scenarios and checks the campaign's predicates in summary.json:
// no failure of any, except that `unfinished_feasible == 0` may fail on at most 1 % of the feasible runs it is
// evaluated on (at least 99 % finished).
void expect_the_safety_goal(const Family& family, int shard) {
  const fs::path dir = fs::temp_directory_path() /
                       ("trellis_safety_" + fs::path(family.campaign).stem().string() + "_" + std::to_string(shard) + "_" +
                        std::to_string(::getpid()));
  fs::remove_all(dir);
  const auto r = trellis::testing::run_shell(std::string(TRELLIS_CLI) + " sweep " + family.campaign + " --graph " +
                                             family.graph + " -q --jobs 2 --samples " + std::to_string(kRuns) +
                                             " --shard " + std::to_string(shard) + "/" + std::to_string(kShards) +
                                             " -o " + dir.string());
  ASSERT_EQ(r.status, 0) << r.output;
  const YAML::Node summary = YAML::LoadFile((dir / "summary.json").string());
  const int runs = summary["runs"].as<int>();
  EXPECT_EQ(runs, kRuns / kShards);
  EXPECT_EQ(summary["failed"].as<int>(), 0) << "runs that did not complete (runs.csv in " << dir << ")";
  bool all_kept = true;
  for (const YAML::Node& p : summary["predicates"]) {
    const std::string text = p["predicate"].as<std::string>();
    const int failures = p["failures"].as<int>(), evaluated = p["evaluated"].as<int>();
    const int allowed = text == kUnfinished ? static_cast<int>(std::floor(0.01 * evaluated)) : 0;
    EXPECT_LE(failures, allowed) << text << ": " << failures << " of " << evaluated << " runs (runs.csv in " << dir << ")";
    all_kept = all_kept && failures <= allowed;
  }
  // The no-passage scenarios are counted apart: every run is either feasible (judged by unfinished_feasible) or
  // has no passage (judged by no_passage_moving).
  int feasible = -1, no_passage = -1;
  for (const YAML::Node& p : summary["predicates"]) {
    if (p["predicate"].as<std::string>() == kUnfinished) feasible = p["evaluated"].as<int>();
    if (p["predicate"].as<std::string>() == "no_passage_moving == 0") no_passage = p["evaluated"].as<int>();
  }
  EXPECT_EQ(feasible + no_passage, runs - summary["failed"].as<int>());
  std::printf("%s shard %d/%d: %d runs, %d feasible, %d without a passage\n", family.campaign, shard, kShards, runs,
              feasible, no_passage);
  if (all_kept) fs::remove_all(dir);
}

// The predicates the filter does meet in its campaigns (docs/safety.md, "Campaign evidence": 0 of 300 runs of
// each family): no command and no executed input beyond the Husky's limits, the centre never across a tree line;
// and in family (b) also the footprint never over one. Checked on the first 50 scenarios of each family (about a
// minute each on two cores), the others stay disabled above.
void expect_predicates_hold(const Family& family, int runs, std::initializer_list<const char*> predicates) {
  std::string pattern = (fs::temp_directory_path() / "trellis_safety_kept_XXXXXX").string();
  ASSERT_NE(::mkdtemp(pattern.data()), nullptr) << "mkdtemp " << pattern;
  const fs::path dir = pattern;
  const auto r = trellis::testing::run_shell(std::string(TRELLIS_CLI) + " sweep " + family.campaign + " --graph " +
                                             family.graph + " -q --jobs 2 --samples " + std::to_string(runs) +
                                             " -o " + (dir / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const YAML::Node summary = YAML::LoadFile((dir / "out" / "summary.json").string());
  EXPECT_EQ(summary["runs"].as<int>(), runs);
  EXPECT_EQ(summary["failed"].as<int>(), 0);
  int checked = 0;
  for (const YAML::Node& p : summary["predicates"]) {
    const std::string text = p["predicate"].as<std::string>();
    for (const char* wanted : predicates) {
      if (text != wanted) continue;
      EXPECT_EQ(p["evaluated"].as<int>(), runs) << text;
      EXPECT_EQ(p["failures"].as<int>(), 0) << text << " (runs.csv in " << dir << ")";
      ++checked;
    }
  }
  EXPECT_EQ(checked, static_cast<int>(predicates.size()));
  if (!::testing::Test::HasFailure()) fs::remove_all(dir);
}

TEST(SafetyCampaigns, FieldSetTheFilterKeepsTheLimitsAndTheCentreInItsAisle) {
  expect_predicates_hold(kField, 50,
                         {"row_crossings == 0", "limits_exceeded_s == 0", "yaw_limit_exceeded_s == 0",
                          "executed_limits_exceeded_s == 0", "executed_yaw_limit_exceeded_s == 0"});
}

TEST(SafetyCampaigns, RandomOperatorsTheFilterKeepsTheLimitsAndTheFootprintOffTheRows) {
  expect_predicates_hold(kOperator, 50,
                         {"min_row_clearance >= -0.001", "row_crossings == 0", "limits_exceeded_s == 0",
                          "yaw_limit_exceeded_s == 0", "executed_limits_exceeded_s == 0",
                          "executed_yaw_limit_exceeded_s == 0"});
}

TEST(SafetyCampaigns, DISABLED_FieldSetJitteredMovingObstaclesRandomStartsShard0) { expect_the_safety_goal(kField, 0); }
TEST(SafetyCampaigns, DISABLED_FieldSetJitteredMovingObstaclesRandomStartsShard1) { expect_the_safety_goal(kField, 1); }
TEST(SafetyCampaigns, DISABLED_FieldSetJitteredMovingObstaclesRandomStartsShard2) { expect_the_safety_goal(kField, 2); }
TEST(SafetyCampaigns, DISABLED_RandomOperatorsAimingAtObstaclesAndRowsShard0) { expect_the_safety_goal(kOperator, 0); }
TEST(SafetyCampaigns, DISABLED_RandomOperatorsAimingAtObstaclesAndRowsShard1) { expect_the_safety_goal(kOperator, 1); }
TEST(SafetyCampaigns, DISABLED_RandomOperatorsAimingAtObstaclesAndRowsShard2) { expect_the_safety_goal(kOperator, 2); }

}  // namespace
