// trellis sweep as a user runs it: the same runs.csv whatever the number of worker processes, shards or MPI
// ranks, and after a campaign killed halfway is resumed; failed runs recorded while the campaign goes on; a
// folder that holds a campaign is never overwritten. The campaign machinery is under test here, not the
// controller: no assertion looks at a failure rate.

#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "tests/support/shell_command.h"
#include <tuple>

extern char** environ;

namespace {

namespace fs = std::filesystem;

const char* kCampaign = "tests/sweep/campaigns/small_exp7.yaml";

using Result = trellis::testing::ShellResult;
using trellis::testing::run_shell;

Result shell(const std::string& command) { return run_shell(command); }

Result trellis(const std::string& arguments) { return shell(std::string(TRELLIS_CLI) + " " + arguments); }

// Every folder of this process under one root of its own (removed at the end), so that test processes running
// side by side, from one build or two, never share a folder.
const fs::path& test_root() {
  static const fs::path root = fs::temp_directory_path() / ("trellis_sweep_test_" + std::to_string(::getpid()));
  return root;
}

class RemoveTestRoot : public ::testing::Environment {
 public:
  void TearDown() override { fs::remove_all(test_root()); }
};
const auto* const remove_test_root = ::testing::AddGlobalTestEnvironment(new RemoveTestRoot);

std::string fresh_dir(const std::string& name) {
  const fs::path d = test_root() / name;
  fs::remove_all(d);
  fs::create_directories(d.parent_path());
  return d.string();
}

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// runs.csv without its last column (wall_time_s, the one that differs between two executions).
std::vector<std::string> table_without_wall_time(const std::string& dir) {
  std::vector<std::string> rows = lines_of(dir + "/runs.csv");
  for (std::string& r : rows) r = r.substr(0, r.rfind(','));
  return rows;
}

std::string read(const std::string& path) { return trellis::testing::read_text(path); }

// The reference: the small campaign with one worker process, computed once.
const std::vector<std::string>& reference_table() {
  static const std::vector<std::string> table = [] {
    const std::string dir = fresh_dir("reference");
    const Result r = trellis(std::string("sweep ") + kCampaign + " -q --jobs 1 -o " + dir);
    EXPECT_EQ(r.status, 0) << r.output;
    return table_without_wall_time(dir);
  }();
  return table;
}

TEST(Sweep, WritesOneRowPerRunTheSummaryAndTheFigures) {
  const std::string dir = fresh_dir("outputs");
  const Result r = trellis(std::string("sweep ") + kCampaign + " --jobs 2 -o " + dir);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("small_exp7: 12 runs (12 completed, 0 failed)"), std::string::npos) << r.output;
  const auto rows = lines_of(dir + "/runs.csv");
  ASSERT_EQ(rows.size(), 13u);
  EXPECT_EQ(rows[0], "run,seed,controller/tracker/lyap.k_x,controller/cbf.K,controller/cbf.turn_side,max_abs_u,e_xy_rms,"
                     "min_obstacle_clearance,row_crossings,status,error,wall_time_s");
  for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_EQ(rows[i].rfind(std::to_string(i - 1) + ",", 0), 0u) << rows[i];
  const std::string summary = read(dir + "/summary.json");
  EXPECT_NE(summary.find("\"runs\": 12,"), std::string::npos) << summary;
  EXPECT_NE(summary.find("{\"predicate\": \"row_crossings == 0\", \"evaluated\": 12,"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"command\": \"trellis run "), std::string::npos);
  for (const char* f : {"histogram_e_xy_rms.png", "cdf_max_abs_u.png", "scatter_controller_cbf_K_max_abs_u.png"})
    EXPECT_GT(fs::file_size(dir + "/" + f), 1000u) << f;
}

TEST(Sweep, TheTableIsTheSameWithOneOrTwoWorkers) {
  const std::string dir = fresh_dir("two_jobs");
  const Result r = trellis(std::string("sweep ") + kCampaign + " -q --jobs 2 -o " + dir);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(table_without_wall_time(dir), reference_table());
}

TEST(Sweep, TheWorstRunIsReproducedByItsCommand) {
  const std::string dir = fresh_dir("reproduce");
  ASSERT_EQ(trellis(std::string("sweep ") + kCampaign + " -q -o " + dir).status, 0);
  const std::string summary = read(dir + "/summary.json");
  const auto at = summary.find("\"command\": \"") + 12;
  std::string command = summary.substr(at, summary.find("\"}", at) - at);
  const auto value_at = summary.rfind("\"value\": ", at) + 9;
  const std::string value = summary.substr(value_at, summary.find(',', value_at) - value_at);
  ASSERT_EQ(command.rfind("trellis run ", 0), 0u);
  const std::string run_dir = fresh_dir("reproduce_run");
  const Result r = shell(std::string(TRELLIS_CLI) + command.substr(7) + " --no-plots -q -o " + run_dir);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(read(run_dir + "/metrics.json").find("\"min_obstacle_clearance\": " + value + ","), std::string::npos)
      << value << "\n" << read(run_dir + "/metrics.json");
}

// --graph runs the campaign's draws on another graph (a variant: another controller on the same scene): the same
// runs, seeds and values, the variant's metrics, and the variant in the summary and the reproducing commands.
TEST(Sweep, TheGraphOptionRunsTheSameDrawsOnAVariant) {
  const std::string variant = fresh_dir("variant") + ".yaml";
  // exp7 with a wind ten times stronger: the same parameters, other results.
  std::ofstream(variant) << "base: " << fs::absolute("graphs/exp7.yaml").string() << "\n"
                         << "blocks:\n  disturbance: {type: world.disturbance, params: {C_d: 1.0}}\n";
  const std::string dir = fresh_dir("on_variant");
  const Result r = trellis(std::string("sweep ") + kCampaign + " -q --jobs 2 --graph " + variant + " -o " + dir);
  ASSERT_EQ(r.status, 0) << r.output;
  const std::vector<std::string> rows = table_without_wall_time(dir);
  const std::vector<std::string>& reference = reference_table();
  ASSERT_EQ(rows.size(), reference.size());
  EXPECT_EQ(rows[0], reference[0]);
  // run, seed and the three varied values (the first five columns) as on the campaign's own graph; the metrics not.
  auto values = [](const std::string& row) {
    std::size_t at = 0;
    for (int i = 0; i < 5; ++i) at = row.find(',', at) + 1;
    return std::make_pair(row.substr(0, at), row.substr(at));
  };
  for (std::size_t i = 1; i < rows.size(); ++i) {
    EXPECT_EQ(values(rows[i]).first, values(reference[i]).first) << i;
    EXPECT_NE(values(rows[i]).second, values(reference[i]).second) << i;
  }
  const std::string summary = read(dir + "/summary.json");
  EXPECT_NE(summary.find("\"graph\": \"" + variant + "\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"command\": \"trellis run " + variant), std::string::npos) << summary;
  // A resumption with the campaign's own graph is another campaign, refused.
  EXPECT_EQ(trellis(std::string("sweep ") + kCampaign + " -q --resume -o " + dir).status, 2);
}

// Starts a sweep in the background; returns its pid.
pid_t spawn_sweep(const std::string& dir, const std::string& extra) {
  const std::string command = std::string("exec ") + TRELLIS_CLI + " sweep " + kCampaign + " -q --jobs 1 -o " + dir + " " + extra +
                              " >/dev/null 2>&1";
  const char* argv[] = {"/bin/sh", "-c", command.c_str(), nullptr};
  pid_t pid = -1;
  posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char* const*>(argv), environ);
  return pid;
}

// Waits until the table holds at least `rows` runs (or 60 s pass).
void wait_for_rows(const std::string& dir, std::size_t rows) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (lines_of(dir + "/runs.csv").size() < rows + 1 && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
}

TEST(Sweep, ACampaignKilledHalfwayIsResumedToTheSameTable) {
  const std::string dir = fresh_dir("killed");
  const pid_t pid = spawn_sweep(dir, "");
  wait_for_rows(dir, 4);
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  const std::size_t kept = lines_of(dir + "/runs.csv").size() - 1;
  EXPECT_GE(kept, 4u);
  EXPECT_LT(kept, 12u) << "the campaign finished before it was killed; the test proves nothing";
  EXPECT_FALSE(fs::exists(dir + "/summary.json"));
  const Result resumed = trellis(std::string("sweep ") + kCampaign + " -q --resume -o " + dir);
  ASSERT_EQ(resumed.status, 0) << resumed.output;
  EXPECT_EQ(table_without_wall_time(dir), reference_table());
}

TEST(Sweep, AnInterruptedCampaignSaysSoAndResumes) {
  const std::string dir = fresh_dir("interrupted");
  const pid_t pid = spawn_sweep(dir, "");
  wait_for_rows(dir, 3);
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const Result resumed = trellis(std::string("sweep ") + kCampaign + " -q --resume -o " + dir);
  ASSERT_EQ(resumed.status, 0) << resumed.output;
  EXPECT_EQ(table_without_wall_time(dir), reference_table());
}

TEST(Sweep, AFolderThatHoldsACampaignIsNeverOverwritten) {
  const std::string dir = fresh_dir("existing");
  ASSERT_EQ(trellis(std::string("sweep ") + kCampaign + " -q -o " + dir).status, 0);
  const std::string before = read(dir + "/runs.csv");
  const Result again = trellis(std::string("sweep ") + kCampaign + " -q -o " + dir);
  EXPECT_EQ(again.status, 1);
  EXPECT_NE(again.output.find("already holds a campaign's runs.csv; --resume continues it"), std::string::npos) << again.output;
  // Another version of the campaign (here: more samples) cannot resume into it.
  const Result other = trellis(std::string("sweep ") + kCampaign + " -q --resume --samples 7 -o " + dir);
  EXPECT_EQ(other.status, 2);
  EXPECT_NE(other.output.find("holds runs of another version of the campaign"), std::string::npos) << other.output;
  EXPECT_EQ(read(dir + "/runs.csv"), before);
  // Resuming a finished campaign runs nothing and rewrites the same table.
  ASSERT_EQ(trellis(std::string("sweep ") + kCampaign + " -q --resume -o " + dir).status, 0);
  EXPECT_EQ(read(dir + "/runs.csv"), before);
}

TEST(Sweep, ShardsMergeIntoTheSameTable) {
  const std::string a = fresh_dir("shard0"), b = fresh_dir("shard1"), c = fresh_dir("shard2"), merged = fresh_dir("merged");
  ASSERT_EQ(trellis(std::string("sweep ") + kCampaign + " -q --shard 0/3 -o " + a).status, 0);
  ASSERT_EQ(trellis(std::string("sweep ") + kCampaign + " -q --shard 1/3 -o " + b).status, 0);
  EXPECT_EQ(lines_of(a + "/runs.csv").size(), 5u);  // runs 0, 3, 6, 9
  // Two shards of three: the merge says what is missing and fails.
  const Result partial = trellis(std::string("sweep merge ") + kCampaign + " " + a + " " + b + " -q -o " + merged);
  EXPECT_EQ(partial.status, 3);
  EXPECT_NE(partial.output.find("the shards hold 8 of the campaign's 12 runs"), std::string::npos) << partial.output;
  ASSERT_EQ(trellis(std::string("sweep ") + kCampaign + " -q --shard 2/3 -o " + c).status, 0);
  const Result r = trellis(std::string("sweep merge ") + kCampaign + " " + a + " " + b + " " + c + " -q -o " + merged);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(table_without_wall_time(merged), reference_table());
}

TEST(Sweep, RunsThatFailAreRecordedAndTheCampaignGoesOn) {
  const std::string dir = fresh_dir("timeouts");
  // A wall-time limit no run can meet: runs of 3,000 simulated seconds (600,000 ticks, seconds of wall time at
  // least) against 0.3 s. Every run is stopped and recorded as failed, and the campaign completes. (A limit of
  // microseconds would not do: on a loaded machine the parent may see a short run's whole row before it looks
  // at the clock, and a run that finished is rightly recorded as completed.)
  const std::string file = dir + ".yaml";
  std::ofstream(file) << read(kCampaign) << "run_timeout: 0.3\n";
  std::string text = read(file);
  text.replace(text.find("../../../graphs/exp7.yaml"), 25, fs::absolute("graphs/exp7.yaml").string());
  std::ofstream(file) << text;
  const Result r = trellis("sweep " + file + " --jobs 2 --set clock.duration=3000 -o " + dir);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("12 runs (0 completed, 12 failed)"), std::string::npos) << r.output;
  const auto rows = lines_of(dir + "/runs.csv");
  ASSERT_EQ(rows.size(), 13u);
  EXPECT_NE(rows[5].find(",failed,timed out: still running after 0.3"), std::string::npos) << rows[5];
  EXPECT_NE(read(dir + "/summary.json").find("\"failed\": 12,"), std::string::npos);
}

TEST(Sweep, BadCampaignsStartNoRun) {
  const std::string dir = fresh_dir("bad");
  const Result r = trellis("sweep tests/sweep/campaigns/does_not_exist.yaml -o " + dir);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_FALSE(fs::exists(dir + "/runs.csv"));
  EXPECT_EQ(trellis(std::string("sweep ") + kCampaign + " --jobs 0").status, 2);
  EXPECT_EQ(trellis(std::string("sweep ") + kCampaign + " --shard 3/3").status, 2);
}

// The shipped campaigns (graphs/campaigns), small: every run recorded and summarised. Their failure rates are
// results (docs/campaigns.md), not assertions.
TEST(Sweep, TheShippedCampaignsRunSmall) {
  for (const auto& [name, samples, runs] : std::vector<std::tuple<std::string, int, int>>{
           {"exp7_field_jitter", 4, 4}, {"exp2a_random_operator", 4, 4}, {"exp1_gain_sweep", 1, 48}}) {
    const std::string dir = fresh_dir("shipped_" + name);
    const Result r = trellis("sweep graphs/campaigns/" + name + ".yaml -q --samples " + std::to_string(samples) + " -o " + dir);
    ASSERT_EQ(r.status, 0) << name << ": " << r.output;
    EXPECT_EQ(lines_of(dir + "/runs.csv").size(), static_cast<std::size_t>(runs) + 1) << name;
    EXPECT_NE(read(dir + "/summary.json").find("\"runs\": " + std::to_string(runs) + ","), std::string::npos) << name;
  }
}

// The jitter campaign moves Exp 7's cones as parameters; at their nominal values the run is exp7's.
TEST(Sweep, TheMovableConesAtTheirNominalPlacesAreExp7) {
  const std::string plain = fresh_dir("exp7_plain"), movable = fresh_dir("exp7_movable");
  ASSERT_EQ(trellis("run graphs/exp7.yaml --no-plots -q --set clock.duration=40 -o " + plain).status, 0);
  const Result r = trellis("run graphs/exp7.yaml --no-plots -q --set clock.duration=40 -o " + movable +
                           " --set 'obstacles.scene=\"\"' --set 'obstacles.static_names=Obs1, Obs2, Obs3' --set "
                           "'obstacles.static=[{x: 10, y: -2.8, r_safe: 0.6}, {x: -1.2, y: -3.8, r_safe: 0.6}, {x: 10, y: -7.7, r_safe: 0.6}]'");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(read(plain + "/signals.csv"), read(movable + "/signals.csv"));
  const std::string campaign = read("graphs/campaigns/exp7_field_jitter.yaml");
  EXPECT_NE(campaign.find("obstacles.static: [{x: 10, y: -2.8, r_safe: 0.6}, {x: -1.2, y: -3.8, r_safe: 0.6}, {x: 10, y: -7.7, r_safe: 0.6}]"),
            std::string::npos) << "the campaign's cones are no longer the ones this test checks";
}

#ifdef TRELLIS_MPIRUN
TEST(Sweep, TwoMpiRanksWriteTheSingleProcessTable) {
  const std::string dir = fresh_dir("mpi");
  // Loopback and shared memory only; root is allowed because CI runs as root.
  const Result r = shell(std::string("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 ") + TRELLIS_MPIRUN +
                         " --oversubscribe --mca btl self,vader --mca oob_tcp_if_include lo -np 2 " + TRELLIS_CLI +
                         " sweep " + kCampaign + " -q -o " + dir);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(table_without_wall_time(dir), reference_table());
  EXPECT_NE(read(dir + "/summary.json").find("\"runs\": 12,"), std::string::npos);
}
#endif

}  // namespace
