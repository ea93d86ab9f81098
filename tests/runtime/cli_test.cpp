// The trellis executable: exit codes, messages, and that a bad graph never starts a run.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;

struct Result {
  int status = -1;
  std::string output;  // stdout and stderr
};

Result trellis(const std::string& arguments) {
  const std::string command = std::string(TRELLIS_CLI) + " " + arguments + " 2>&1";
  Result r;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return r;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) r.output += buffer;
  const int raw = pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

TEST(Cli, CheckAcceptsAGoodGraph) {
  const Result r = trellis("check graphs/examples/unicycle_circle.yaml");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("unicycle_circle: ok: 2 blocks"), std::string::npos) << r.output;
}

TEST(Cli, BadGraphExitsWithStatusTwoAndTheLocation) {
  const Result r = trellis("check tests/runtime/bad_graphs/width_mismatch.yaml");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("tests/runtime/bad_graphs/width_mismatch.yaml:9:5: error: width mismatch"), std::string::npos)
      << r.output;
}

TEST(Cli, BadGraphNeverStartsARun) {
  const fs::path dir = fs::temp_directory_path() / "trellis_cli_bad_run";
  fs::remove_all(dir);
  const Result r = trellis("run tests/runtime/bad_graphs/algebraic_loop.yaml -o " + dir.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("nothing was run"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir));
}

TEST(Cli, RunWritesLogMetricsResolvedGraphAndPlots) {
  const fs::path dir = fs::temp_directory_path() / "trellis_cli_run";
  fs::remove_all(dir);
  const Result r = trellis("run graphs/examples/unicycle_circle.yaml --set clock.duration=2 -o " + dir.string());
  EXPECT_EQ(r.status, 0) << r.output;
  for (const char* f : {"signals.csv", "metrics.json", "graph.yaml", "trajectory.png"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
}

TEST(Cli, BlocksListsAndDocumentsTypes) {
  const Result list = trellis("blocks");
  EXPECT_EQ(list.status, 0);
  EXPECT_NE(list.output.find("plant.unicycle"), std::string::npos);
  const Result doc = trellis("blocks math.saturation");
  EXPECT_EQ(doc.status, 0);
  EXPECT_NE(doc.output.find("lower"), std::string::npos);
  EXPECT_NE(doc.output.find("in  u"), std::string::npos) << doc.output;
  EXPECT_EQ(trellis("blocks no.such").status, 1);
}

// Each parameter with its default (Table III's K for the CBF), kind, range, unit and doc.
TEST(Cli, BlocksShowsEachParametersDefault) {
  const Result doc = trellis("blocks safety.cbf");
  EXPECT_EQ(doc.status, 0);
  EXPECT_NE(doc.output.find("  K                  default 0.08; a real number in [0, inf) [1/s]\n"
                            "                     barrier growth constant of J = K B + C, Eq. (31)"),
            std::string::npos)
      << doc.output;
  EXPECT_NE(doc.output.find("turn_side          default left; one of: left, right"), std::string::npos) << doc.output;
  const Result waypoints = trellis("blocks reference.waypoints");
  EXPECT_NE(waypoints.output.find("offset             default [0, 0]; a list of 2 real numbers [m]"), std::string::npos)
      << waypoints.output;
}

TEST(Cli, DrawShowsSubsystemsAsClusters) {
  const Result r = trellis("draw tests/runtime/graphs/with_subsystem.yaml");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("subgraph \"cluster_first\""), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"first/twice\":o0 -> \"second/twice\":i0"), std::string::npos) << r.output;
}

TEST(Cli, ParamsListsEveryTunableWithItsOverridePathAndWhereItWasSet) {
  const Result r = trellis("params graphs/exp2a.yaml --set controller.k_jx=1.2");
  EXPECT_EQ(r.status, 0) << r.output;
  auto row = [&](const std::string& path) {
    const auto at = r.output.find("\n  " + path + " ");
    return at == std::string::npos ? std::string() : r.output.substr(at + 1, r.output.find('\n', at + 1) - at - 1);
  };
  // A subsystem parameter: value, default, unit, where it was set.
  EXPECT_NE(row("controller.k_jx").find("1.2"), std::string::npos) << r.output;
  EXPECT_NE(row("controller.k_jx").find("1.5"), std::string::npos);
  EXPECT_NE(row("controller.k_jx").find("m/s"), std::string::npos);
  EXPECT_NE(row("controller.k_jx").find("--set controller.k_jx=1.2"), std::string::npos);
  // Where exp2a.yaml sets c (its line, found in the file, column of the value).
  std::ifstream exp2a("graphs/exp2a.yaml");
  std::string text;
  int c_line = 0;
  for (int n = 1; std::getline(exp2a, text); ++n) {
    if (text.find("      c: 0.7") == 0) c_line = n;
  }
  ASSERT_GT(c_line, 0);
  EXPECT_NE(row("controller.c").find("graphs/exp2a.yaml:" + std::to_string(c_line) + ":10"), std::string::npos)
      << row("controller.c");
  // The block parameters it feeds say so; a block parameter left at its default lists the default and range.
  EXPECT_NE(row("controller/blend.k_jx").find("<- controller.k_jx"), std::string::npos) << row("controller/blend.k_jx");
  EXPECT_NE(row("controller/tracker/lyap.k_x").find("graphs/subsystems/lyapunov_tracker.yaml:"), std::string::npos)
      << row("controller/tracker/lyap.k_x");
  EXPECT_NE(row("stick.damping_ratio").find("(0, inf)"), std::string::npos) << row("stick.damping_ratio");
  EXPECT_NE(row("stick.damping_ratio").find("default"), std::string::npos);
  EXPECT_NE(row("controller/stick_in.sample_time").find("<- controller.sample_time"), std::string::npos);
  // Graph settings.
  EXPECT_NE(row("clock.duration").find("graphs/exp2a.yaml:"), std::string::npos) << row("clock.duration");
  EXPECT_NE(row("solver.rtol").find("1e-06"), std::string::npos) << row("solver.rtol");
}

TEST(Cli, ParamsOfABadGraphIsAnInvalidGraph) {
  const Result r = trellis("params graphs/exp2a.yaml --set lyap.k_x=0.8");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("the graph has no block 'lyap' (did you mean 'controller/tracker/lyap'?)"), std::string::npos)
      << r.output;
}

TEST(Cli, UnknownCommandIsAUsageError) { EXPECT_EQ(trellis("fly").status, 1); }

// A duration whose tick count overflows 64 bits is an error at the --set that gave it, not an abort.
TEST(Cli, AnOverflowingDurationIsAnInvalidGraph) {
  const Result r = trellis("check graphs/examples/unicycle_circle.yaml --set clock.duration=1e18");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--set clock.duration=1e18: error: clock.duration 1000000000000000000 s is more than 2^63 "
                          "base periods of 1/100 s"),
            std::string::npos)
      << r.output;
}

// Graphs that used to abort the CLI (std::overflow_error, YAML::InvalidNode) or that `check` accepted and `run`
// then read out of bounds: both commands exit 2 with the place, and nothing is run.
TEST(Cli, HostileGraphsAreInvalidGraphsNeverAborts) {
  const fs::path dir = fs::temp_directory_path() / "trellis_cli_hostile_run";
  for (const char* file : {"export_slice_too_large.yaml", "composed_slice_too_large.yaml", "index_too_large.yaml",
                           "sample_time_too_large.yaml", "rates_without_common_base.yaml", "duration_too_long.yaml",
                           "series_not_a_list.yaml", "bands_not_a_list.yaml", "background_not_regular.yaml"}) {
    const std::string path = std::string("tests/runtime/bad_graphs/") + file;
    const Result check = trellis("check " + path);
    EXPECT_EQ(check.status, 2) << file << "\n" << check.output;
    EXPECT_NE(check.output.find(path + ":"), std::string::npos) << check.output;
    fs::remove_all(dir);
    const Result run = trellis("run " + path + " -o " + dir.string());
    EXPECT_EQ(run.status, 2) << file << "\n" << run.output;
    EXPECT_FALSE(fs::exists(dir)) << file;
  }
}

// `log: {period: 0.02}` without signals is valid: it used to throw YAML::InvalidNode (SIGABRT).
TEST(Cli, ALogWithOnlyAPeriodIsChecked) {
  const fs::path file = fs::temp_directory_path() / "trellis_cli_log_period.yaml";
  std::ofstream(file) << "clock: {base_period: 0.01, duration: 1}\nblocks:\n  c: {type: sources.constant}\n"
                         "log: {period: 0.02}\n";
  const Result r = trellis("check " + file.string());
  EXPECT_EQ(r.status, 0) << r.output;
  fs::remove(file);
}

}  // namespace
