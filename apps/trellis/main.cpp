// The trellis command line: run, check, params, blocks, draw, deploy, launch, sweep. Parsed with CLI11, one
// subcommand per command, each with its own --help; docs/cli.md describes every option and the exit statuses.

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "apps/trellis/commands.h"
#include "runtime/output_formats.h"
#include "runtime/plugin_loader.h"

namespace {

using trellis::cli::Options;

constexpr const char* kExitStatus =
    "exit status: 0 ok, 1 usage, 2 invalid graph or option value, 3 run failed (a block, the solver, a signal\n"
    "  that is not finite, or an output that cannot be written), 130 run interrupted by SIGINT, 143 by SIGTERM";

// The value of --duration (s, in [0, 1e7]), --rt-priority (SCHED_FIFO, a whole number in [0, 99]; 0 leaves the
// scheduler alone) or --cpu (a whole number in [0, 1023]); false, with a message, when it is not a number of
// that range.
bool read_deploy_option(const std::string& flag, const std::string& text, Options& options) {
  char* end = nullptr;
  const double number = std::strtod(text.c_str(), &end);
  const bool duration = flag == "--duration";
  const double high = duration ? 1e7 : flag == "--cpu" ? 1023 : 99;
  const bool parsed = !text.empty() && *end == '\0';
  const bool whole = duration || std::floor(number) == number;
  if (!parsed || !(number >= 0 && number <= high) || !whole) {
    std::fprintf(stderr, "trellis: %s takes %s in [0, %g]%s, got '%s'\n", flag.c_str(),
                 duration ? "a number of seconds" : "a whole number", high,
                 duration ? "" : flag == "--cpu" ? " (a CPU index)" : " (a SCHED_FIFO priority; 0: none)", text.c_str());
    return false;
  }
  if (duration) options.duration_s = number;
  else if (flag == "--rt-priority") options.rt_priority = static_cast<int>(number);
  else options.cpu = static_cast<int>(number);
  return true;
}

// --jobs N (a whole number in [1, 1024]), --shard I/N (0 <= I < N <= 1e6) or --samples N (in [1, 1e9]); false,
// with a message, otherwise.
bool read_sweep_option(const std::string& flag, const std::string& text, Options& options) {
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

// An option given once per value (`--set a=1 --set b=2`): it never takes the next positional argument too.
CLI::Option* repeated(CLI::App* command, const std::string& names, std::vector<std::string>& into, const std::string& doc) {
  return command->add_option(names, into, doc)->allow_extra_args(false);
}

// The overrides every command that loads a graph takes.
void add_overrides(CLI::App* command, Options& o) {
  repeated(command, "-s,--set", o.load.sets,
           "BLOCK.PARAM=VALUE (also PARAM[i], PARAM[i][j], PARAM[i].FIELD; quote them in a shell)");
  repeated(command, "-p,--params", o.load.override_files, "a parameter file of 'PATH: VALUE' lines, applied before --set");
}

void add_log_selection(CLI::App* command, Options& o) {
  repeated(command, "--log", o.load.log_selectors,
           "log these signals too: 'block.port', 'block.*', 'sub/*', or 'all' (docs/yaml-reference.md, \"Logging\")");
}

void add_quiet(CLI::App* command, Options& o) {
  command->add_flag("-q,--quiet", o.quiet, "print only errors (no warnings, progress or summary line)");
}

CLI::App* add_graph_command(CLI::App& app, const char* name, const char* doc, Options& o) {
  CLI::App* command = app.add_subcommand(name, doc);
  command->add_option("graph", o.positional, "the graph file (GRAPH.yaml)")->required()->expected(1);
  add_overrides(command, o);
  return command;
}

// The raw values of the options whose range the commands' own messages explain (status 2, not 1).
struct RangedValues {
  std::string duration, rt_priority, cpu, jobs, shard, samples, plot_format, log_format;
};

void build(CLI::App& app, Options& o, RangedValues& v) {
  app.require_subcommand(1);
  app.footer(kExitStatus);
  app.set_version_flag("--version", std::string("trellis ") + TRELLIS_VERSION);

  CLI::App* run = add_graph_command(
      app, "run",
      "simulate; writes DIR/signals.csv, metrics.json, graph.yaml and the graph's plots (each as NAME.partial until "
      "whole). SIGINT/SIGTERM stop the run at the next tick, keep the log and write metrics.json with \"status\": "
      "\"interrupted\"",
      o);
  run->add_option("-o,--output", o.output, "the run folder (default out/<graph name>, see docs/cli.md); an earlier "
                                           "run's files there are removed first");
  run->add_flag_callback("--no-plots", [&o] { o.plots = false; }, "write no figures");
  run->add_option("--plot-format", v.plot_format, "png,svg,pdf: every figure in these formats instead of the graph's");
  run->add_option("--log-format", v.log_format, "csv,mcap: also DIR/signals.mcap, for Foxglove Studio and PlotJuggler");
  add_log_selection(run, o);
  add_quiet(run, o);

  CLI::App* check = add_graph_command(app, "check", "validate only: load and compile the graph, run nothing", o);
  add_log_selection(check, o);
  add_quiet(check, o);

  add_graph_command(app, "params",
                    "every tunable: override path, value, default, unit, range and where it was set", o);

  CLI::App* blocks = app.add_subcommand("blocks", "list block types, or document the types named");
  blocks->add_option("type", o.positional, "block types to document (e.g. math.gain)");

  CLI::App* draw = add_graph_command(app, "draw", "the diagram as Graphviz DOT (dot -Tsvg turns it into a picture)", o);
  draw->add_option("-o,--output", o.output, "the .dot file to write (default: standard output)");
  add_quiet(draw, o);

  CLI::App* deploy = add_graph_command(
      app, "deploy",
      "run on the wall clock (I/O blocks talk to DDS and drivers) until the graph ends, the duration passes, or "
      "SIGINT/SIGTERM; logs and real-time statistics go to DIR",
      o);
  deploy->add_option("-o,--output", o.output, "the run folder (default out/<graph name>)");
  deploy->add_option("--duration", v.duration, "seconds before it stops, in [0, 1e7]");
  deploy->add_option("--rt-priority", v.rt_priority, "SCHED_FIFO priority in [0, 99]; 0 leaves the scheduler alone");
  deploy->add_option("--cpu", v.cpu, "pin the loop to this CPU, in [0, 1023]");
  deploy->add_flag("--lock-memory", o.lock_memory, "mlockall: no page faults in the loop");
  deploy->add_option("--log-format", v.log_format, "csv,mcap: also DIR/signals.mcap");
  add_log_selection(deploy, o);
  add_quiet(deploy, o);

  CLI::App* launch = app.add_subcommand(
      "launch", "start a deployment's processes (trellis deploy each) on one DDS domain, forward SIGINT/SIGTERM, stop "
                "them in reverse order and report how each ended (docs/deploy.md)");
  launch->add_option("file", o.positional, "the launch file (FILE.yaml)")->required()->expected(1);
  launch->add_option("-o,--output", o.output, "each process writes to DIR/<name>/ (default: the file's output)");
  launch->add_option("--duration", v.duration, "seconds before everything is stopped, in [0, 1e7]");

  CLI::App* sweep = app.add_subcommand(
      "sweep", "a campaign: its base graph run with parameters from grids and distributions, in worker processes "
               "(under mpirun, across the MPI job); writes DIR/runs.csv, summary.json and the campaign's figures "
               "(docs/campaigns.md)");
  sweep->add_option("campaign", o.positional, "the campaign file (CAMPAIGN.yaml)")->expected(1);
  sweep->add_option("-o,--output", o.output, "the campaign folder (default out/<campaign name>)");
  sweep->add_option("-j,--jobs", v.jobs, "worker processes in [1, 1024] (default: one per core)");
  sweep->add_flag("--resume", o.resume, "continue an interrupted campaign in its folder");
  sweep->add_option("--shard", v.shard, "I/N: run only the runs k with k % N == I (merge them with 'sweep merge')");
  sweep->add_option("--samples", v.samples, "replace the file's samples per grid point, in [1, 1e9]");
  sweep->add_option("--graph", o.graph, "replace the campaign's base graph (a variant: another controller, the same draws)");
  add_overrides(sweep, o);
  add_quiet(sweep, o);
  // `sweep merge CAMPAIGN SHARD_DIR... -o DIR`: the command sees "merge" as its first positional.
  CLI::App* merge = sweep->add_subcommand("merge", "one campaign from its shards' folders (docs/campaigns.md)");
  merge->add_option("campaign", o.positional, "the campaign file, then the shards' folders")->required();
  merge->add_option("-o,--output", o.output, "the merged campaign's folder")->required();
  add_overrides(merge, o);
  add_quiet(merge, o);
  merge->callback([&o] { o.positional.insert(o.positional.begin(), "merge"); });
}

// --plot-format or --log-format: a comma-separated list of known formats (the log's must hold csv, which plots and
// sweeps read); false, with a message, otherwise.
bool read_format_option(const char* flag, const std::string& text, Options& o) {
  const bool plot = std::string(flag) == "--plot-format";
  std::string why;
  auto formats = trellis::parse_format_list(text, plot ? trellis::kPlotFormats : trellis::kLogFormats, why);
  if (formats && !plot && std::find(formats->begin(), formats->end(), "csv") == formats->end()) {
    formats.reset();
    why = "signals.csv is always written (plots and sweeps read it); list csv too, e.g. csv,mcap";
  }
  if (!formats) {
    std::fprintf(stderr, "trellis: %s %s: %s\n", flag, text.c_str(), why.c_str());
    return false;
  }
  (plot ? o.plot_formats : o.log_formats) = *formats;
  return true;
}

// The ranged options' values, checked; false (with the message) for the first out of range.
bool read_ranged(const RangedValues& v, Options& o) {
  const std::pair<const char*, const std::string*> deploy[] = {
      {"--duration", &v.duration}, {"--rt-priority", &v.rt_priority}, {"--cpu", &v.cpu}};
  for (const auto& [flag, text] : deploy)
    if (!text->empty() && !read_deploy_option(flag, *text, o)) return false;
  const std::pair<const char*, const std::string*> sweep[] = {
      {"--jobs", &v.jobs}, {"--shard", &v.shard}, {"--samples", &v.samples}};
  for (const auto& [flag, text] : sweep)
    if (!text->empty() && !read_sweep_option(flag, *text, o)) return false;
  if (!v.plot_format.empty() && !read_format_option("--plot-format", v.plot_format, o)) return false;
  if (!v.log_format.empty() && !read_format_option("--log-format", v.log_format, o)) return false;
  return true;
}

int dispatch(const std::string& command, const Options& options) {
  using namespace trellis::cli;
  if (command == "run") return run_command(options);
  if (command == "check") return check_command(options);
  if (command == "params") return params_command(options);
  if (command == "blocks") return blocks_command(options);
  if (command == "draw") return draw_command(options);
  if (command == "launch") return launch_command(options);
  if (command == "sweep") return sweep_command(options);
  return deploy_command(options);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace trellis::cli;
  CLI::App app{"trellis: block diagrams of human-robot shared control, simulated and deployed", "trellis"};
  Options options;
  RangedValues ranged;
  build(app, options, ranged);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);  // the help of the command it follows, on standard output; status 0
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "trellis: %s\n", e.what());
    if (argc < 2) std::fputs(app.help().c_str(), stderr);
    else std::fputs("(trellis --help lists the commands, trellis COMMAND --help a command's options)\n", stderr);
    return kUsage;
  }
  if (!read_ranged(ranged, options)) return kInvalidValue;
  // Plugins that TRELLIS_PLUGINS names join the registry before a command looks a block type up; one that cannot
  // be used is an invalid graph's error (status 2).
  try {
    trellis::load_environment_plugins();
  } catch (const trellis::PluginError& e) {
    std::fprintf(stderr, "trellis: %s\n", e.what());
    return kInvalidGraph;
  }
  const std::string command = app.get_subcommands().front()->get_name();
  // The commands report a graph's faults (status 2) and a run's (status 3) themselves; an exception that still
  // escapes is reported as a failed run rather than ending in std::terminate's abort.
  try {
    return dispatch(command, options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "trellis: %s failed: %s\n", command.c_str(), e.what());
    return kRunFailed;
  }
}
