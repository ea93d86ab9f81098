// The campaign runner's costs (docs/performance.md, "Campaigns"):
//  1. the per-run overhead of a campaign's run (load and compile the graph, set up and tear down the simulation,
//     format the row; the worker process's fork, pipe and reaping) against the simulation of a 60 s exp7 run;
//  2. runs per second of tests/sweep/campaigns/bench_exp7.yaml with --jobs 1, --jobs 2 and 2 MPI ranks.
// Usage: sweep_bench [RUNS]   (from the repository root; RUNS per throughput measurement, default 24)

#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "apps/trellis/sweep/campaign.h"
#include "apps/trellis/sweep/process_pool.h"
#include "apps/trellis/sweep/run_table.h"
#include "runtime/compiled_graph.h"
#include "runtime/graph_spec.h"
#include "runtime/run.h"

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void overhead() {
  const trellis::LoadOptions options{{}, {"clock.duration=60"}};
  std::vector<double> setup, simulate, teardown;
  for (int i = 0; i < 9; ++i) {
    auto t = Clock::now();
    auto graph = trellis::compile_graph(trellis::load_graph("graphs/exp7.yaml", options));
    setup.push_back(since(t));
    t = Clock::now();
    const trellis::RunResult r = trellis::run_for_metrics(*graph);
    simulate.push_back(r.wall_time_s);
    const double whole_run = since(t);
    t = Clock::now();
    graph.reset();
    teardown.push_back(since(t) + (whole_run - r.wall_time_s));  // Simulator set-up and metrics report included
  }
  // A worker process per run: fork, pipe, a row back, reaping; with a run that does nothing.
  int n = 0;
  trellis::sweep::PoolTasks tasks;
  tasks.next = [&]() -> std::optional<std::int64_t> { return n < 400 ? std::optional<std::int64_t>(n++) : std::nullopt; };
  tasks.run = [](std::int64_t k) { return std::to_string(k) + ",row\n"; };
  tasks.failed = [](std::int64_t, const std::string&, double) { return std::string(); };
  tasks.finished = [](std::int64_t, const std::string&) {};
  const auto t = Clock::now();
  trellis::sweep::run_pool(tasks, {1, 60, nullptr});
  const double process = since(t) / 400;
  const double s = median(setup), sim = median(simulate), down = median(teardown);
  const double over = s + down + process;
  std::printf("per-run overhead, exp7 60 s (medians of 9): load+compile %.2f ms, set-up+teardown %.2f ms, worker "
              "process %.2f ms; simulation %.1f ms; overhead %.2f %% of the run\n",
              1e3 * s, 1e3 * down, 1e3 * process, 1e3 * sim, 100 * over / (over + sim));
}

double runs_per_second(const std::string& launcher, const std::string& jobs, int runs) {
  const std::string dir = (std::filesystem::temp_directory_path() / "trellis_sweep_bench").string();
  std::filesystem::remove_all(dir);
  const std::string command = launcher + TRELLIS_CLI + std::string(" sweep tests/sweep/campaigns/bench_exp7.yaml -q ") +
                              jobs + " --samples " + std::to_string(runs) + " -o " + dir + " >/dev/null 2>&1";
  const auto t = Clock::now();
  const int status = std::system(command.c_str());
  const double wall = since(t);
  if (status != 0) {
    std::printf("  (failed: %s)\n", command.c_str());
    return 0;
  }
  return runs / wall;
}

}  // namespace

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::atoi(argv[1]) : 24;
  overhead();
  const double one = runs_per_second("", "--jobs 1", runs);
  const double two = runs_per_second("", "--jobs 2", runs);
  std::printf("throughput, %d runs of 60 s: --jobs 1 %.2f runs/s, --jobs 2 %.2f runs/s (%.2fx)\n", runs, one, two, two / one);
#ifdef TRELLIS_MPIRUN
  const double mpi = runs_per_second(std::string("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 ") +
                                         TRELLIS_MPIRUN + " --oversubscribe --mca btl self,vader --mca oob_tcp_if_include lo -np 2 ",
                                     "--jobs 1", runs);
  std::printf("throughput, 2 MPI ranks of 1 worker each: %.2f runs/s (%.2fx --jobs 1)\n", mpi, mpi / one);
#endif
  return 0;
}
