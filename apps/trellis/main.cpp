// The trellis command line: run, check, params, blocks, draw, deploy, launch.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "apps/trellis/commands.h"
#include "runtime/output_formats.h"
#include "runtime/plugin_loader.h"

namespace {

void usage(std::FILE* to) {
  std::fputs(
      "usage:\n"
      "  trellis run GRAPH.yaml [-o DIR] [--set BLOCK.PARAM=VALUE]... [-p PARAMS.yaml]... [--no-plots]\n"
      "              [--plot-format png,svg,pdf] [--log-format csv,mcap]\n"
      "      simulate; writes DIR/signals.csv, DIR/metrics.json, DIR/graph.yaml and the graph's plots\n"
      "      (--plot-format: every figure in these formats instead of the graph's; --log-format csv,mcap: also\n"
      "      DIR/signals.mcap, for Foxglove Studio and PlotJuggler; deploy takes --log-format too)\n"
      "      (DIR defaults to out/<graph name>; an earlier run's files there are removed first). Each file gets its\n"
      "      name only once whole (until then NAME.partial). SIGINT/SIGTERM stop the run at the next tick, keep\n"
      "      the log and write metrics.json with \"status\": \"interrupted\"\n"
      "      --set and -p reach one element of a list parameter too: BLOCK.PARAM[i], BLOCK.PARAM[i][j],\n"
      "      BLOCK.PARAM[i].FIELD (quote them in a shell)\n"
      "  trellis check GRAPH.yaml [--set ...] [-p ...]   validate only\n"
      "  trellis params GRAPH.yaml [--set ...] [-p ...]  every tunable: override path, value, default, unit,\n"
      "                                                 range and where it was set\n"
      "  trellis blocks [TYPE]                          list block types, or document one\n"
      "  trellis draw GRAPH.yaml [-o FILE.dot]          the diagram as Graphviz DOT\n"
      "  trellis deploy GRAPH.yaml [-o DIR] [--duration S] [--rt-priority N] [--cpu N] [--lock-memory]\n"
      "      run on the wall clock (I/O blocks talk to DDS and drivers) until the graph ends, the duration\n"
      "      passes, or SIGINT/SIGTERM; logs and real-time statistics go to DIR (default out/<graph name>)\n"
      "  trellis sweep CAMPAIGN.yaml [-o DIR] [--jobs N] [--resume] [--shard I/N] [--samples N] [--graph G]\n"
      "                [--set ...] [-q]\n"
      "      a campaign: the campaign's base graph run with parameters from grids and distributions, in N worker\n"
      "      processes (default: one per core; under mpirun, across the MPI job); writes DIR/runs.csv (a row per\n"
      "      run, appended as it finishes), summary.json, the campaign's figures (DIR defaults to out/<campaign>).\n"
      "      --resume continues an interrupted campaign; --shard I/N runs only the runs k with k % N == I;\n"
      "      --samples replaces the file's samples, --graph its base graph (a variant: another controller, the\n"
      "      same draws), --set and -p apply to every run (all part of the campaign)\n"
      "  trellis sweep merge CAMPAIGN.yaml SHARD_DIR... -o DIR   one campaign from its shards (docs/campaigns.md)\n"
      "  trellis launch FILE.yaml [-o DIR] [--duration S]\n"
      "      start the deployment's processes (trellis deploy each) on one DDS domain, forward SIGINT/SIGTERM,\n"
      "      stop them in reverse order and report how each ended (docs/deploy.md)\n"
      "exit status: 0 ok, 1 usage, 2 invalid graph or option value, 3 run failed (a block, the solver, a signal\n"
      "  that is not finite, or an output that cannot be written), 130 run interrupted by SIGINT, 143 by SIGTERM\n",
      to);
}

// The value of --duration (s, in [0, 1e7]), --rt-priority (SCHED_FIFO, a whole number in [0, 99]; 0 leaves the
// scheduler alone) or --cpu (a whole number in [0, 1023]); false, with a message, when it is not a number of
// that range.
bool read_deploy_option(const std::string& flag, const char* text, trellis::cli::Options& options) {
  char* end = nullptr;
  const double number = std::strtod(text, &end);
  const bool duration = flag == "--duration";
  const double high = duration ? 1e7 : flag == "--cpu" ? 1023 : 99;
  const bool parsed = end != text && *end == '\0';
  const bool whole = duration || std::floor(number) == number;
  if (!parsed || !(number >= 0 && number <= high) || !whole) {
    std::fprintf(stderr, "trellis: %s takes %s in [0, %g]%s, got '%s'\n", flag.c_str(),
                 duration ? "a number of seconds" : "a whole number", high,
                 duration ? "" : flag == "--cpu" ? " (a CPU index)" : " (a SCHED_FIFO priority; 0: none)", text);
    return false;
  }
  if (duration) options.duration_s = number;
  else if (flag == "--rt-priority") options.rt_priority = static_cast<int>(number);
  else options.cpu = static_cast<int>(number);
  return true;
}

// --jobs N (a whole number in [1, 1024]), --shard I/N (0 <= I < N <= 1e6) or --samples N (in [1, 1e9]); false,
// with a message, otherwise.
bool read_sweep_option(const std::string& flag, const std::string& text, trellis::cli::Options& options) {
  auto whole = [](const std::string& s, long long high, int& into) {
    char* end = nullptr;
    const long long v = std::strtoll(s.c_str(), &end, 10);
    if (s.empty() || *end != '\0' || v < 0 || v > high) return false;
    into = static_cast<int>(v);
    return true;
  };
  if (flag == "--samples") {
    int samples = 0;
    if (whole(text, 1000000000, samples) && samples >= 1) {
      options.samples = samples;
      return true;
    }
    std::fprintf(stderr, "trellis: --samples takes a whole number of draws per grid point in [1, 1e9], got '%s'\n", text.c_str());
    return false;
  }
  if (flag == "--jobs") {
    if (whole(text, 1024, options.jobs) && options.jobs >= 1) return true;
    std::fprintf(stderr, "trellis: --jobs takes a whole number of worker processes in [1, 1024], got '%s'\n", text.c_str());
    return false;
  }
  const auto slash = text.find('/');
  if (slash != std::string::npos && whole(text.substr(0, slash), 1000000, options.shard_index) &&
      whole(text.substr(slash + 1), 1000000, options.shard_count) && options.shard_count >= 1 &&
      options.shard_index < options.shard_count) {
    return true;
  }
  std::fprintf(stderr, "trellis: --shard takes I/N with 0 <= I < N <= 1000000 (shard I of N), got '%s'\n", text.c_str());
  return false;
}

// Runs the command named on the command line.
int dispatch(const std::string& command, const trellis::cli::Options& options) {
  using namespace trellis::cli;
  if (command == "run") return run_command(options);
  if (command == "check") return check_command(options);
  if (command == "params") return params_command(options);
  if (command == "blocks") return blocks_command(options);
  if (command == "draw") return draw_command(options);
  if (command == "launch") return launch_command(options);
  if (command == "sweep") return sweep_command(options);
  if (command == "deploy") return deploy_command(options);
  std::fprintf(stderr, "trellis: unknown command '%s'\n", command.c_str());
  usage(stderr);
  return kUsage;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace trellis::cli;
  if (argc < 2 || !std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "--help")) {
    usage(argc < 2 ? stderr : stdout);
    return argc < 2 ? kUsage : kOk;
  }
  const std::string command = argv[1];
  Options options;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* flag) -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "trellis: %s needs a value\n", flag);
        return nullptr;
      }
      return argv[++i];
    };
    if (a == "-o" || a == "--output" || a == "--set" || a == "-s" || a == "-p" || a == "--params") {
      const char* v = value(a.c_str());
      if (!v) return kUsage;
      if (a == "-o" || a == "--output") options.output = v;
      else if (a == "-p" || a == "--params") options.load.override_files.push_back(v);
      else options.load.sets.push_back(v);
    } else if (a.rfind("--set=", 0) == 0) {
      options.load.sets.push_back(a.substr(6));
    } else if (a == "--duration" || a == "--rt-priority" || a == "--cpu") {
      const char* v = value(a.c_str());
      if (!v) return kUsage;
      if (!read_deploy_option(a, v, options)) return kInvalidValue;
    } else if (a == "--jobs" || a == "-j" || a == "--shard" || a == "--samples") {
      const char* v = value(a.c_str());
      if (!v) return kUsage;
      if (!read_sweep_option(a == "-j" ? "--jobs" : a, v, options)) return kInvalidValue;
    } else if (a == "--graph") {
      const char* v = value(a.c_str());
      if (!v) return kUsage;
      options.graph = v;
    } else if (a == "--resume") {
      options.resume = true;
    } else if (a == "--lock-memory") {
      options.lock_memory = true;
    } else if (a == "--plot-format" || a == "--log-format") {
      const char* v = value(a.c_str());
      if (!v) return kUsage;
      const bool plot = a == "--plot-format";
      std::string why;
      auto formats = trellis::parse_format_list(v, plot ? trellis::kPlotFormats : trellis::kLogFormats, why);
      if (formats && !plot && std::find(formats->begin(), formats->end(), "csv") == formats->end()) {
        formats.reset();
        why = "signals.csv is always written (plots and sweeps read it); list csv too, e.g. csv,mcap";
      }
      if (!formats) {
        std::fprintf(stderr, "trellis: %s %s: %s\n", a.c_str(), v, why.c_str());
        return kInvalidValue;
      }
      (plot ? options.plot_formats : options.log_formats) = *formats;
    } else if (a == "--no-plots") {
      options.plots = false;
    } else if (a == "-q" || a == "--quiet") {
      options.quiet = true;
    } else if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "trellis: unknown option '%s'\n", a.c_str());
      usage(stderr);
      return kUsage;
    } else {
      options.positional.push_back(a);
    }
  }
  // Plugins that TRELLIS_PLUGINS names join the registry before a command looks a block type up; one that cannot
  // be used is an invalid graph's error (status 2).
  try {
    trellis::load_environment_plugins();
  } catch (const trellis::PluginError& e) {
    std::fprintf(stderr, "trellis: %s\n", e.what());
    return kInvalidGraph;
  }
  // The commands report a graph's faults (status 2) and a run's (status 3) themselves; an exception that still
  // escapes is reported as a failed run rather than ending in std::terminate's abort.
  try {
    return dispatch(command, options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "trellis: %s failed: %s\n", command.c_str(), e.what());
    return kRunFailed;
  }
}
