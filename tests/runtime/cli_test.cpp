// The trellis executable: exit codes, messages, that a bad graph never starts a run, and that a run's outputs
// never look complete when they are not (full disk, signals, an earlier run in the folder).

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "runtime/signal_log.h"

extern char** environ;

namespace {

namespace fs = std::filesystem;

struct Result {
  int status = -1;
  std::string output;  // stdout and stderr
};

// A shell command's status and output (its stderr too).
Result shell(const std::string& line) {
  const std::string command = line + " 2>&1";
  Result r;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return r;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) r.output += buffer;
  const int raw = pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

Result trellis(const std::string& arguments) { return shell(std::string(TRELLIS_CLI) + " " + arguments); }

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
// Structured ports show their layout, so that a user learns the names to address them by.
TEST(Cli, BlocksShowsTheLayoutOfStructuredPorts) {
  const Result r = trellis("blocks safety.cbf");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("layout records {x, y, vx, vy, r_safe}"), std::string::npos) << r.output;
  const Result pose = trellis("blocks plant.unicycle");
  EXPECT_NE(pose.output.find("layout {x, y, psi}"), std::string::npos) << pose.output;
}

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

// A block's label is its name, type and rate on three lines: DOT's \n line break, not a literal backslash-n.
TEST(Cli, DrawLabelsABlockWithItsNameTypeAndRateOnThreeLines) {
  const Result r = trellis("draw graphs/examples/unicycle_circle.yaml");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("robot\\nplant.unicycle\\ncontinuous"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("\\\\n"), std::string::npos) << r.output;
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
  EXPECT_NE(row("solver.type").find("cvode|erk|rk4"), std::string::npos) << row("solver.type");
  EXPECT_NE(row("solver.table").find("dormand_prince"), std::string::npos) << row("solver.table");
}

TEST(Cli, ParamsShowTheElementsOverridesSet) {
  const Result r = trellis("params graphs/exp2a.yaml --set 'obstacles.path_motion[0].speed=0.5'");
  EXPECT_EQ(r.status, 0) << r.output;
  const auto at = r.output.find("\n  obstacles.path_motion ");
  ASSERT_NE(at, std::string::npos) << r.output;
  const std::string row = r.output.substr(at + 1, r.output.find('\n', at + 1) - at - 1);
  EXPECT_NE(row.find("[[0.5, 0.6, 0], [1, 0.6, 38]]"), std::string::npos) << row;  // the value the run uses
  EXPECT_NE(row.find("graphs/exp2a.yaml:"), std::string::npos) << row;             // the whole value's place
  EXPECT_NE(row.find(", [0].speed at --set obstacles.path_motion[0].speed=0.5"), std::string::npos) << row;
}

TEST(Cli, TheResolvedGraphOfARunHoldsTheWholeValueAnElementOverrideChanged) {
  const fs::path dir = fs::temp_directory_path() / "trellis_cli_element_run";
  fs::remove_all(dir);
  const Result r = trellis("run graphs/examples/unicycle_circle.yaml --no-plots --set clock.duration=0.1 "
                           "--set 'robot.initial_pose[2]=1.5' -o " + dir.string());
  EXPECT_EQ(r.status, 0) << r.output;
  std::ifstream in(dir / "graph.yaml");
  const std::string resolved((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(resolved.find("initial_pose: [0, 0, 1.5]"), std::string::npos) << resolved;
}

// A run folder is a reproducible record: its graph.yaml names every file the run read (scenes, waypoint tables,
// plot backgrounds) by an absolute path, so it checks from the folder itself.
TEST(Cli, TheResolvedGraphOfARunChecksFromItsRunFolder) {
  const fs::path dir = fs::temp_directory_path() / "trellis_cli_resolved_check";
  fs::remove_all(dir);
  const Result run = trellis("run graphs/exp7.yaml --no-plots --set clock.duration=0.1 -o " + dir.string());
  ASSERT_EQ(run.status, 0) << run.output;
  const Result check = trellis("check " + (dir / "graph.yaml").string());
  EXPECT_EQ(check.status, 0) << check.output;
}

TEST(Cli, ParamsOfABadGraphIsAnInvalidGraph) {
  const Result r = trellis("params graphs/exp2a.yaml --set lyap.k_x=0.8");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("the graph has no block 'lyap' (did you mean 'controller/tracker/lyap'?)"), std::string::npos)
      << r.output;
}

TEST(Cli, UnknownCommandIsAUsageError) { EXPECT_EQ(trellis("fly").status, 1); }

TEST(Cli, UsageErrorsExitWithStatusOne) {
  EXPECT_EQ(trellis("").status, 1);  // no command
  const Result unknown = trellis("run graphs/examples/unicycle_circle.yaml --bogus");
  EXPECT_EQ(unknown.status, 1) << unknown.output;
  EXPECT_NE(unknown.output.find("--bogus"), std::string::npos) << unknown.output;
  EXPECT_EQ(trellis("check").status, 1);                          // no graph
  EXPECT_EQ(trellis("run a.yaml b.yaml").status, 1);              // two graphs
  EXPECT_EQ(trellis("run graphs/examples/unicycle_circle.yaml --set").status, 1);  // an option without its value
}

TEST(Cli, VersionIsTheProjects) {
  const Result r = trellis("--version");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output, std::string("trellis ") + TRELLIS_VERSION + "\n");
}

// Each command's --help lists its own options (and exits 0); the top-level help lists the commands.
TEST(Cli, EachCommandHasItsOwnHelp) {
  const std::pair<const char*, std::vector<const char*>> commands[] = {
      {"run", {"--set", "--params", "--output", "--no-plots", "--log", "--quiet"}},
      {"check", {"--set", "--log", "--quiet"}},
      {"deploy", {"--duration", "--rt-priority", "--cpu", "--lock-memory"}},
      {"sweep", {"--jobs", "--resume", "--shard", "--samples", "--graph", "merge"}},
      {"launch", {"--output", "--duration"}},
      {"draw", {"--output"}},
  };
  for (const auto& [command, options] : commands) {
    const Result r = trellis(std::string(command) + " --help");
    EXPECT_EQ(r.status, 0) << command << ": " << r.output;
    for (const char* option : options) EXPECT_NE(r.output.find(option), std::string::npos) << command << " " << option << ":\n" << r.output;
  }
  EXPECT_EQ(trellis("run --help").output.find("--rt-priority"), std::string::npos);  // not deploy's options
  const Result all = trellis("--help");
  EXPECT_EQ(all.status, 0);
  for (const char* command : {"run", "check", "params", "blocks", "draw", "deploy", "launch", "sweep"})
    EXPECT_NE(all.output.find(command), std::string::npos) << command;
  EXPECT_NE(all.output.find("exit status: 0 ok, 1 usage, 2 invalid graph"), std::string::npos) << all.output;
}

// exp2a's tracker gives up the printed Theorem 2 (Table III's k_x): a warning, which --quiet leaves out; errors stay.
TEST(Cli, QuietLeavesOutWarningsButNotErrors) {
  const Result loud = trellis("check graphs/exp2a.yaml");
  ASSERT_EQ(loud.status, 0) << loud.output;
  ASSERT_NE(loud.output.find("warning:"), std::string::npos) << loud.output;
  for (const char* command : {"check", "draw"}) {
    const Result quiet = trellis(std::string(command) + " graphs/exp2a.yaml -q");
    EXPECT_EQ(quiet.status, 0) << quiet.output;
    EXPECT_EQ(quiet.output.find("warning:"), std::string::npos) << command << ": " << quiet.output;
  }
  EXPECT_EQ(trellis("check graphs/exp2a.yaml --quiet").output, "");
  const Result bad = trellis("check tests/runtime/bad_graphs/width_mismatch.yaml -q");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("error: width mismatch"), std::string::npos) << bad.output;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A full disk, file by file: the output is written through NAME.partial, here a link to /dev/full (every write
// fails with ENOSPC). The run fails with status 3 and names the file and the error; nothing under the final name
// looks complete, and metrics.json (when it can be written) says "failed", never "completed".
TEST(CliOutputs, AWriteThatFailsEndsTheRunWithStatusThree) {
  for (const std::string file : {"graph.yaml", "signals.csv", "trajectory.png", "metrics.json"}) {
    const fs::path dir = fresh_dir("trellis_cli_full_" + file);
    fs::create_symlink("/dev/full", dir / (file + ".partial"));
    const Result r = trellis("run graphs/examples/unicycle_circle.yaml --set clock.duration=2 -o " + dir.string());
    EXPECT_EQ(r.status, 3) << file << ": " << r.output;
    EXPECT_NE(r.output.find("cannot write"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(file + ".partial': No space left on device"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / file)) << file;
    const std::string metrics = read_text(dir / "metrics.json");
    EXPECT_EQ(metrics.find("completed"), std::string::npos) << file << ": " << metrics;
    if (file == "signals.csv" || file == "trajectory.png") {
      EXPECT_NE(metrics.find("\"status\": \"failed\""), std::string::npos) << metrics;
      EXPECT_NE(metrics.find("No space left on device"), std::string::npos) << metrics;
    }
  }
}

// A complete run renames every file to its own name and leaves no .partial file.
TEST(CliOutputs, ACompletedRunLeavesNoPartialFile) {
  const fs::path dir = fresh_dir("trellis_cli_complete");
  const Result r = trellis("run graphs/examples/unicycle_circle.yaml --set clock.duration=2 -o " + dir.string());
  ASSERT_EQ(r.status, 0) << r.output;
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_NE(entry.path().extension(), ".partial") << entry.path();
  EXPECT_NE(read_text(dir / "metrics.json").find("\"status\": \"completed\""), std::string::npos);
}

// An earlier run's files (its log, metrics, resolved graph and the figures its graph.yaml names) are removed
// before a new run starts; other files stay.
TEST(CliOutputs, AnEarlierRunsFilesAreRemoved) {
  const fs::path dir = fresh_dir("trellis_cli_earlier");
  ASSERT_EQ(trellis("run graphs/examples/unicycle_circle.yaml --set clock.duration=1 -o " + dir.string()).status, 0);
  ASSERT_TRUE(fs::exists(dir / "trajectory.png"));
  std::ofstream(dir / "notes.txt") << "mine\n";
  // A different graph, without figures: nothing of the first run may stay beside its files.
  const Result r = trellis("run graphs/examples/shared_control_line.yaml --no-plots --set clock.duration=1 -o " +
                           dir.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_FALSE(fs::exists(dir / "trajectory.png"));
  EXPECT_TRUE(fs::exists(dir / "notes.txt"));
  EXPECT_NE(read_text(dir / "metrics.json").find("\"graph\": \"shared_control_line\""), std::string::npos);
  EXPECT_NE(read_text(dir / "graph.yaml").find("shared_control_line"), std::string::npos);
}

// Starts `trellis ARGS...` with its output into `log`; returns its pid.
pid_t spawn_trellis(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> all = {TRELLIS_CLI};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, TRELLIS_CLI, &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

class CliInterrupt : public ::testing::TestWithParam<int> {};

// A long run, stopped by SIGINT or SIGTERM once it has begun writing its log: it stops at the next tick, keeps
// every row it computed (whole rows, as many as metrics.json counts ticks), says "interrupted" and exits with
// 128 + the signal's number.
TEST_P(CliInterrupt, ASignalEndsTheRunCleanly) {
  const int sig = GetParam();
  const fs::path dir = fresh_dir("trellis_cli_interrupt_" + std::to_string(sig));
  const pid_t pid = spawn_trellis({"run", "graphs/examples/unicycle_circle.yaml", "--set", "clock.duration=1e5", "-o",
                                   dir.string()},
                                  dir.parent_path() / ("trellis_cli_interrupt_" + std::to_string(sig) + ".log"));
  ASSERT_GT(pid, 0);
  const fs::path partial = dir / "signals.csv.partial";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  std::error_code ec;
  while (!(fs::exists(partial, ec) && fs::file_size(partial, ec) > 0) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_GT(fs::file_size(partial, ec), 0u) << "the run never began writing its log";
  ASSERT_EQ(::kill(pid, sig), 0);
  int raw = 0;
  ASSERT_EQ(::waitpid(pid, &raw, 0), pid);
  ASSERT_TRUE(WIFEXITED(raw)) << "killed by signal " << WTERMSIG(raw);
  EXPECT_EQ(WEXITSTATUS(raw), 128 + sig);

  EXPECT_FALSE(fs::exists(partial));
  const std::string metrics = read_text(dir / "metrics.json");
  EXPECT_NE(metrics.find("\"status\": \"interrupted\""), std::string::npos) << metrics;
  EXPECT_NE(metrics.find(sig == SIGINT ? "\"interrupted_by\": \"SIGINT\"" : "\"interrupted_by\": \"SIGTERM\""),
            std::string::npos)
      << metrics;
  const trellis::SignalTable log = trellis::read_signal_csv((dir / "signals.csv").string());  // throws on a cut row
  const std::string ticks = "\"ticks\": " + std::to_string(log.data[0].size()) + ",";
  EXPECT_NE(metrics.find(ticks), std::string::npos) << ticks << " in " << metrics;
  EXPECT_LT(log.data[0].back(), 1e5);
}

INSTANTIATE_TEST_SUITE_P(SigintAndSigterm, CliInterrupt, ::testing::Values(SIGINT, SIGTERM));

// A folder of its own under the system's temporary directory (mkdtemp: other worktrees run these tests too).
fs::path own_temp_dir() {
  std::string pattern = (fs::temp_directory_path() / "trellis_cli_XXXXXX").string();
  if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  return pattern;
}

// `trellis ARGS` run in `dir`, so that its default folders (out/...) are made there.
Result trellis_in(const fs::path& dir, const std::string& arguments) {
  return shell("cd " + dir.string() + " && " + TRELLIS_CLI + " " + arguments);
}

// Without -o a run writes out/<graph name>; each -p file adds "+<its stem>", so that a run with other parameters
// keeps the plain run's folder; a variant file is named after itself, not after its base.
TEST(CliOutputs, DefaultFoldersAreNamedAfterTheGraphAndItsParameterFiles) {
  const fs::path dir = own_temp_dir();
  const std::string graph = fs::absolute("graphs/examples/unicycle_circle.yaml").string();
  std::ofstream(dir / "slow.yaml") << "robot.initial_pose: [0, 0, 0.5]\n";
  std::ofstream(dir / "my_variant.yaml") << "base: " << graph << "\n";
  const std::string options = " --no-plots -q --set clock.duration=0.1";
  ASSERT_EQ(trellis_in(dir, "run " + graph + options).status, 0);
  const Result with_params = trellis_in(dir, "run " + graph + options + " -p slow.yaml");
  ASSERT_EQ(with_params.status, 0) << with_params.output;
  const Result variant = trellis_in(dir, "run my_variant.yaml" + options);
  ASSERT_EQ(variant.status, 0) << variant.output;
  EXPECT_TRUE(fs::exists(dir / "out/unicycle_circle/signals.csv"));
  EXPECT_TRUE(fs::exists(dir / "out/unicycle_circle+slow/signals.csv"));
  EXPECT_TRUE(fs::exists(dir / "out/my_variant/signals.csv"));
  EXPECT_NE(read_text(dir / "out/my_variant/metrics.json").find("\"graph\": \"my_variant\""), std::string::npos);
  fs::remove_all(dir);
}

// --log adds signals to the log, by name or pattern; a pattern that matches nothing is an invalid graph.
TEST(CliOutputs, LogSelectorsFromTheCommandLine) {
  const fs::path dir = own_temp_dir();
  const Result r = trellis("run graphs/examples/unicycle_circle.yaml --no-plots -q --set clock.duration=0.1 "
                           "--log 'robot.*' --log all -o " + (dir / "run").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const trellis::SignalTable log = trellis::read_signal_csv((dir / "run/signals.csv").string());
  EXPECT_GE(log.column("robot.pose[2]"), 0);
  const Result none = trellis("check graphs/examples/unicycle_circle.yaml --log 'nobody.*'");
  EXPECT_EQ(none.status, 2) << none.output;
  EXPECT_NE(none.output.find("--log nobody.*: error: log pattern 'nobody.*' matches no output"), std::string::npos)
      << none.output;
  fs::remove_all(dir);
}

// What `trellis draw` writes is a picture for Graphviz: `dot -Tsvg` (when installed, as scripts/setup-deps.sh does)
// renders it, with the block's name, type and rate as three lines of its label.
TEST(Cli, DrawIsRenderedByGraphviz) {
  if (std::system("command -v dot >/dev/null 2>&1") != 0) GTEST_SKIP() << "Graphviz's dot is not installed";
  const Result r = shell(std::string(TRELLIS_CLI) + " draw graphs/examples/unicycle_circle.yaml | dot -Tsvg");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* line : {">robot</text>", ">plant.unicycle</text>", ">continuous</text>"})
    EXPECT_NE(r.output.find(line), std::string::npos) << line << " in\n" << r.output;
}

// Deployment options out of their range, or not numbers, are refused before anything starts.
TEST(CliOptions, DeployRejectsValuesOutOfRange) {
  for (const std::string args : {"--cpu 1e30", "--cpu -1", "--cpu 1.5", "--rt-priority nan", "--rt-priority 100",
                                 "--rt-priority x", "--duration inf", "--duration -3"}) {
    const Result r = trellis("deploy graphs/examples/unicycle_circle.yaml " + args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.output;
    const std::string flag = args.substr(0, args.find(' '));
    EXPECT_NE(r.output.find("trellis: " + flag + " takes "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("got '" + args.substr(args.find(' ') + 1) + "'"), std::string::npos) << r.output;
  }
}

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
