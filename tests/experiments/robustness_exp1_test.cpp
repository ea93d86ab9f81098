// Exp 1A and 1B hold their claims over the operator and the tracker, not at one tuned point: the shipped robustness
// campaigns (graphs/campaigns/robust_exp1a.yaml, robust_exp1b.yaml: reaction delay 0.1-1.0 s on a grid, tracker gains
// +-30 %, the remnant's seed) run small through `trellis sweep`, as a user runs them, and every run must pass every
// predicate (the claims of Experiments.Exp1a... and Exp1b... in experiments_test.cpp). docs/robustness-exp1.md has
// the full campaigns' rates.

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

Result trellis(const std::string& arguments) { return trellis::testing::run_shell(std::string(TRELLIS_CLI) + " " + arguments); }
std::string read(const fs::path& path) { return trellis::testing::read_text(path.string()); }

// The number after `"key": ` in a line of summary.json (-1 when the line has no such key).
long field(const std::string& line, const std::string& key) {
  const auto at = line.find("\"" + key + "\": ");
  return at == std::string::npos ? -1 : std::stol(line.substr(at + key.size() + 4));
}

// The predicate lines of summary.json ({"predicate": ..., "evaluated": N, "failures": F, ...}).
std::vector<std::string> predicate_lines(const std::string& summary) {
  std::vector<std::string> lines;
  std::stringstream s(summary);
  for (std::string line; std::getline(s, line);)
    if (line.find("{\"predicate\": ") != std::string::npos) lines.push_back(line);
  return lines;
}

// Runs the campaign with `samples` draws per reaction delay (10 delays) and expects every run completed and every
// predicate evaluated on all of them and passed by all of them.
void expect_every_run_passes(const std::string& campaign, int samples, std::size_t predicates) {
  const fs::path dir = fs::temp_directory_path() / ("trellis_robust_" + campaign + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const Result r = trellis("sweep graphs/campaigns/" + campaign + ".yaml -q --jobs 2 --samples " +
                           std::to_string(samples) + " -o " + dir.string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string summary = read(dir / "summary.json");
  const int runs = 10 * samples;
  const std::string n = std::to_string(runs);
  for (const std::string& count : std::vector<std::string>{"\"runs\": " + n + ",", "\"completed\": " + n + ",", "\"failed\": 0,"})
    EXPECT_NE(summary.find(count), std::string::npos) << count << "\n" << summary;
  const auto lines = predicate_lines(summary);
  EXPECT_EQ(lines.size(), predicates) << "the campaign's predicates are not the claims this test counts";
  for (const auto& line : lines) {
    EXPECT_EQ(field(line, "evaluated"), runs) << line;
    EXPECT_EQ(field(line, "failures"), 0) << line;
  }
  // The worst runs, each with the command that reproduces it.
  if (::testing::Test::HasFailure()) ADD_FAILURE() << summary.substr(summary.find("\"worst\": ["));
  fs::remove_all(dir);
}

// Three stops that stop the robot, a reference that runs away during them, a shortcut through a tree row after a
// release: at every delay of the grid, 2 draws of the gains and seeds each.
TEST(Exp1Robustness, Exp1aShortcutsAfterEveryOperatorAndGainsOfTheRange) {
  expect_every_run_passes("robust_exp1a", 2, 10);
}

// Three longer stops, the reference waiting, no tree-row crossing, the serpentine finished: the same range.
TEST(Exp1Robustness, Exp1bNeverCrossesARowForEveryOperatorAndGainsOfTheRange) {
  expect_every_run_passes("robust_exp1b", 2, 13);
}

}  // namespace
