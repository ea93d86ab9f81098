#pragma once
// The CLI's commands; each returns the process exit status.

#include <cstdint>
#include <string>
#include <vector>

#include "runtime/graph_spec.h"

namespace trellis::cli {

inline constexpr int kOk = 0;
inline constexpr int kUsage = 1;
inline constexpr int kInvalidGraph = 2;
inline constexpr int kInvalidValue = 2;  // an option's value out of its range
inline constexpr int kRunFailed = 3;
// A run stopped by a signal exits with 128 + its number, as a shell reports it: 130 for SIGINT, 143 for SIGTERM.
inline constexpr int kInterruptedBase = 128;

struct Options {
  std::vector<std::string> positional;
  std::string output;
  LoadOptions load;
  bool plots = true;
  std::vector<std::string> plot_formats;  // --plot-format png,svg,pdf: every figure in these (empty: the graph's)
  std::vector<std::string> log_formats;   // --log-format csv,mcap (empty: the graph's log: formats)
  bool quiet = false;
  // deploy
  double duration_s = -1.0;
  int rt_priority = 0;
  int cpu = -1;
  bool lock_memory = false;
  // sweep
  int jobs = 0;  // 0: one per core (one per MPI rank under mpirun)
  bool resume = false;
  int shard_index = 0, shard_count = 1;
  std::int64_t samples = 0;  // 0: the campaign file's
  std::string graph;         // "": the campaign file's base graph
};

int run_command(const Options& options);
int check_command(const Options& options);
int blocks_command(const Options& options);
int draw_command(const Options& options);
int deploy_command(const Options& options);
int launch_command(const Options& options);  // apps/trellis/launch.cpp
int params_command(const Options& options);  // apps/trellis/params_command.cpp
int sweep_command(const Options& options);   // apps/trellis/sweep_command.cpp

}  // namespace trellis::cli
