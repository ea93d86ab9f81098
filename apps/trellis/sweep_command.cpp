// trellis sweep CAMPAIGN.yaml [-o DIR] [--jobs N] [--resume] [--shard I/N], and trellis sweep merge: a campaign
// of runs (apps/trellis/sweep/campaign.h) into DIR: runs.csv, summary.json, the campaign's figures, campaign.json
// (what a resumption and a merge check), and worst/run_<k>/ for the kept logs. docs/campaigns.md.

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <set>
#include <thread>

#include "apps/trellis/commands.h"
#include "apps/trellis/plots.h"
#include "apps/trellis/sweep/campaign.h"
#include "apps/trellis/sweep/campaign_plots.h"
#include "apps/trellis/sweep/cluster.h"
#include "apps/trellis/sweep/process_pool.h"
#include "apps/trellis/sweep/run_one.h"
#include "apps/trellis/sweep/run_table.h"
#include "apps/trellis/sweep/sampling.h"
#include "apps/trellis/sweep/summary.h"
#include "runtime/compiled_graph.h"
#include "runtime/input_file.h"
#include "runtime/output_file.h"
#include "runtime/run.h"
#include "runtime/text_util.h"

namespace trellis::cli {
namespace {

namespace fs = std::filesystem;
using namespace trellis::sweep;
using Clock = std::chrono::steady_clock;

std::atomic<int> sweep_signal{0};
extern "C" void record_sweep_signal(int sig) { sweep_signal.store(sig); }

void catch_sweep_signals() {
  struct sigaction action {};
  action.sa_handler = record_sweep_signal;
  action.sa_flags = SA_RESETHAND;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

std::string path_in(const std::string& dir, const std::string& file) { return (fs::path(dir) / file).string(); }

std::string hex(std::uint64_t v) {
  char text[20];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(v));
  return text;
}

std::optional<Campaign> load(const std::string& file, const Options& o, bool quiet, int& status) {
  try {
    Campaign c = load_campaign(file, CampaignOptions{o.load.override_files, o.load.sets, o.samples, o.graph});
    if (!quiet)
      for (const std::string& w : c.warnings) std::fprintf(stderr, "%s\n", w.c_str());
    return c;
  } catch (const GraphError& e) {
    for (const auto& d : e.diagnostics()) std::fprintf(stderr, "%s\n", d.str().c_str());
    std::fprintf(stderr, "trellis: %zu error%s; no run was started\n", e.diagnostics().size(),
                 e.diagnostics().size() == 1 ? "" : "s");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\ntrellis: no run was started\n", file.c_str(), e.what());
  }
  status = kInvalidGraph;
  return std::nullopt;
}

// The number of runs k < n with k % count == index.
std::int64_t shard_size(std::int64_t n, int index, int count) { return index < n ? (n - index + count - 1) / count : 0; }

// campaign.json: which campaign (by fingerprint) and which shard a folder holds.
std::string campaign_json(const Campaign& c, int index, int count) {
  return "{\n  \"campaign\": " + json_quoted(c.name) + ",\n  \"fingerprint\": \"" + hex(c.fingerprint) + "\",\n  \"runs\": " +
         std::to_string(c.run_count()) + ",\n  \"shard\": \"" + std::to_string(index) + "/" + std::to_string(count) + "\"\n}\n";
}

// Why the folder's campaign.json does not describe `c` ("" when it does).
std::string foreign_folder(const Campaign& c, const std::string& dir) {
  std::string why;
  const auto text = read_input_file(path_in(dir, "campaign.json"), why);
  if (!text) return "it has no readable campaign.json (" + why + ")";
  try {
    const YAML::Node j = YAML::Load(*text);
    if (j["fingerprint"].as<std::string>() != hex(c.fingerprint))
      return "it holds runs of another version of the campaign (the campaign file, the graph or a file it reads changed)";
  } catch (const YAML::Exception&) {
    return "its campaign.json is not readable";
  }
  return "";
}

class Progress {
 public:
  Progress(std::int64_t total, bool shown) : total_(total), shown_(shown), start_(Clock::now()) {}

  void count(bool completed, bool passed) {
    ++done_;
    if (!completed) ++failed_;
    else if (!passed) ++predicate_failures_;
  }

  void show(bool force = false) {
    if (!shown_) return;
    const auto now = Clock::now();
    if (!force && now - last_ < std::chrono::milliseconds(500)) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0 ? static_cast<double>(done_) / elapsed : 0;
    const double eta = rate > 0 ? static_cast<double>(total_ - done_) / rate : 0;
    std::fprintf(stderr, "\r%lld/%lld runs, %lld failed, %lld failing a predicate, %.1f runs/s, ETA %.0f s   ",
                 static_cast<long long>(done_), static_cast<long long>(total_), static_cast<long long>(failed_),
                 static_cast<long long>(predicate_failures_), rate, eta);
  }

  void end() {
    if (shown_ && done_ > 0) {
      show(true);
      std::fputc('\n', stderr);
    }
  }

 private:
  std::int64_t total_, done_ = 0, failed_ = 0, predicate_failures_ = 0;
  bool shown_;
  Clock::time_point start_, last_{};
};

// Reruns the worst runs with their full outputs (signals.csv, metrics.json, graph.yaml, figures).
bool keep_logs(const Campaign& c, const CampaignSummary& s, const std::string& dir, bool quiet) {
  std::set<std::int64_t> runs;
  for (const WorstList& w : s.worst)
    for (std::size_t i = 0; i < w.runs.size() && i < static_cast<std::size_t>(c.keep_logs); ++i) runs.insert(w.runs[i].first);
  bool ok = true;
  for (const std::int64_t k : runs) {
    const std::string run_dir = path_in(dir, "worst/run_" + std::to_string(k));
    try {
      auto graph = compile_graph(load_graph(c.graph, LoadOptions{c.param_files, assignments_of_run(c, k)}));
      RunOptions options;
      options.write_figures = [&](const std::string& d) { render_plots(*graph, d); };
      run_simulation(*graph, run_dir, options);
      if (!quiet) std::printf("  kept the log of run %lld in %s/\n", static_cast<long long>(k), run_dir.c_str());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "trellis: the rerun of run %lld for its log failed: %s\n", static_cast<long long>(k), e.what());
      ok = false;
    }
  }
  return ok;
}

void print_result(const Campaign& c, const CampaignSummary& s, const std::string& dir) {
  std::printf("%s: %lld runs (%lld completed, %lld failed) -> %s/\n", c.name.c_str(), static_cast<long long>(s.runs),
              static_cast<long long>(s.completed), static_cast<long long>(s.failed), dir.c_str());
  if (!c.pass.empty()) {
    const auto [low, high] = wilson_interval(s.predicate_failures, s.completed);
    std::printf("  failing at least one predicate: %lld of %lld completed runs (95 %% CI %.1f-%.1f %%)\n",
                static_cast<long long>(s.predicate_failures), static_cast<long long>(s.completed), 100 * low, 100 * high);
  }
}

// summary.json, the figures and the kept logs of a complete table; the exit status.
int finish_campaign(const Campaign& c, const std::string& dir, std::int64_t expected, bool quiet, bool logs) {
  const std::string table = path_in(dir, "runs.csv");
  try {
    const CampaignSummary s = summarize(c, table, expected);
    write_file_atomically(path_in(dir, "summary.json"), s.json);
    write_campaign_plots(c, table, dir);
    if (!quiet) print_result(c, s, dir);
    if (logs && c.keep_logs > 0 && !keep_logs(c, s, dir, quiet)) return kRunFailed;
    return s.runs == expected ? kOk : kRunFailed;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "trellis: the campaign's results could not be written: %s\n", e.what());
    return kRunFailed;
  }
}

// Folder checks and campaign.json on rank 0; which runs are done already.
int prepare_folder(const Campaign& c, const Options& o, const std::string& dir, std::vector<char>& done) {
  const std::string table = path_in(dir, "runs.csv");
  try {
    fs::create_directories(dir);
    if (fs::exists(table)) {
      if (!o.resume) {
        std::fprintf(stderr, "trellis: %s already holds a campaign's runs.csv; --resume continues it, or give "
                             "another -o folder\n", dir.c_str());
        return kUsage;
      }
      const std::string why = foreign_folder(c, dir);
      if (!why.empty()) {
        std::fprintf(stderr, "trellis: cannot resume in %s: %s\n", dir.c_str(), why.c_str());
        return kInvalidGraph;
      }
      done = read_existing_table(table, c).done;
    }
    write_file_atomically(path_in(dir, "campaign.json"), campaign_json(c, o.shard_index, o.shard_count));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "trellis: %s\n", e.what());
    return kRunFailed;
  }
  return kOk;
}

int run_campaign(const Options& o) {
  Cluster cluster;
  const bool writer = cluster.rank() == 0;
  int status = kOk;
  const auto campaign = load(o.positional[0], o, o.quiet || !writer, status);
  if (!campaign) return status;
  const Campaign& c = *campaign;
  const std::string dir = o.output.empty() ? "out/" + c.name : o.output;
  std::vector<char> done(static_cast<std::size_t>(c.run_count()), 0);
  if (writer) status = prepare_folder(c, o, dir, done);
  if (cluster.share(status) != kOk) return status;
  cluster.share(done);

  // This process's runs: those of its shard, of its rank, not done yet.
  const int stride = o.shard_count * cluster.size();
  std::int64_t next = o.shard_index + static_cast<std::int64_t>(o.shard_count) * cluster.rank();
  auto take = [&]() -> std::optional<std::int64_t> {
    while (next < c.run_count() && done[static_cast<std::size_t>(next)]) next += stride;
    if (next >= c.run_count()) return std::nullopt;
    const std::int64_t k = next;
    next += stride;
    return k;
  };
  const std::int64_t expected = shard_size(c.run_count(), o.shard_index, o.shard_count);
  std::int64_t already = 0;
  for (std::int64_t k = o.shard_index; k < c.run_count(); k += o.shard_count) already += done[static_cast<std::size_t>(k)];
  Progress progress(expected - already, writer && !o.quiet && ::isatty(STDERR_FILENO));

  std::optional<RunTableWriter> table;
  if (writer) table.emplace(path_in(dir, "runs.csv"), c);
  auto record = [&](const std::string& row) {
    std::string why;
    const auto r = parse_row(row.substr(0, row.size() - 1), c, why);
    bool passed = true;
    if (r && r->completed) {
      for (const Predicate& p : c.pass) {
        const auto at = std::find(c.metrics.begin(), c.metrics.end(), p.metric) - c.metrics.begin();
        const auto v = metric_number(r->metrics[static_cast<std::size_t>(at)]);
        if (v && !p.holds(*v)) passed = false;
      }
    }
    table->append(row);
    progress.count(r && r->completed, passed);
    progress.show();
  };
  int ranks_done = 0;
  PoolTasks tasks;
  tasks.next = take;
  tasks.run = [&](std::int64_t k) { return format_row(execute_run(c, k)); };
  tasks.failed = [&](std::int64_t k, const std::string& why, double wall) { return format_row(failed_run(c, k, why, wall)); };
  tasks.finished = [&](std::int64_t, const std::string& row) {
    if (writer) record(row);
    else cluster.send_row(row);
  };
  tasks.idle = [&] {
    if (writer) ranks_done += cluster.receive(record);
    progress.show();
  };
  PoolOptions options;
  options.jobs = o.jobs > 0 ? o.jobs : cluster.distributed() ? 1 : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  options.run_timeout_s = c.run_timeout_s;
  options.interrupt = &sweep_signal;
  catch_sweep_signals();
  bool complete = false;
  try {
    complete = run_pool(tasks, options);
    if (complete && !writer) {
      cluster.send_done();
      return kOk;
    }
    while (complete && ranks_done < cluster.size() - 1) {
      if (sweep_signal.load() != 0) complete = false;
      ranks_done += cluster.receive(record);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  } catch (const std::exception& e) {
    progress.end();
    std::fprintf(stderr, "trellis: campaign stopped: %s (finished runs are in %s/runs.csv; --resume continues)\n",
                 e.what(), dir.c_str());
    if (cluster.distributed()) cluster.abort(kRunFailed);
    return kRunFailed;
  }
  progress.end();
  if (!complete) {
    const int sig = sweep_signal.load();
    std::fprintf(stderr, "trellis: campaign interrupted by %s; the finished runs are in %s/runs.csv; run it again "
                         "with --resume to continue\n", sig == SIGINT ? "SIGINT" : "SIGTERM", dir.c_str());
    if (cluster.distributed()) cluster.abort(kInterruptedBase + sig);
    return kInterruptedBase + sig;
  }
  try {
    table.reset();
    sort_table(path_in(dir, "runs.csv"));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "trellis: %s\n", e.what());
    return kRunFailed;
  }
  return finish_campaign(c, dir, expected, o.quiet, true);
}

// trellis sweep merge CAMPAIGN.yaml SHARD_DIR... -o DIR
int merge_shards(const Options& o) {
  if (o.positional.size() < 3 || o.output.empty()) {
    std::fprintf(stderr, "trellis: sweep merge takes CAMPAIGN.yaml SHARD_DIR... -o DIR\n");
    return kUsage;
  }
  int status = kOk;
  const auto campaign = load(o.positional[1], o, o.quiet, status);
  if (!campaign) return status;
  const Campaign& c = *campaign;
  std::vector<std::string> tables;
  for (std::size_t i = 2; i < o.positional.size(); ++i) {
    const std::string why = foreign_folder(c, o.positional[i]);
    if (!why.empty()) {
      std::fprintf(stderr, "trellis: cannot merge %s: %s\n", o.positional[i].c_str(), why.c_str());
      return kInvalidGraph;
    }
    tables.push_back(path_in(o.positional[i], "runs.csv"));
  }
  try {
    fs::create_directories(o.output);
    const std::int64_t rows = merge_tables(tables, c, path_in(o.output, "runs.csv"));
    write_file_atomically(path_in(o.output, "campaign.json"), campaign_json(c, 0, 1));
    if (rows != c.run_count()) {
      std::fprintf(stderr, "trellis: the shards hold %lld of the campaign's %lld runs; the summary covers those\n",
                   static_cast<long long>(rows), static_cast<long long>(c.run_count()));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "trellis: %s\n", e.what());
    return kRunFailed;
  }
  return finish_campaign(c, o.output, c.run_count(), o.quiet, true);
}

}  // namespace

int sweep_command(const Options& o) {
  if (!o.positional.empty() && o.positional[0] == "merge") return merge_shards(o);
  if (o.positional.size() != 1) {
    std::fprintf(stderr, "trellis: sweep takes one campaign file (or: sweep merge CAMPAIGN.yaml SHARD_DIR... -o DIR)\n");
    return kUsage;
  }
#ifndef TRELLIS_HAVE_MPI
  if (Cluster::launched_by_mpi()) {
    const char* size = std::getenv("OMPI_COMM_WORLD_SIZE");
    if (size != nullptr && std::string(size) != "1") {
      std::fprintf(stderr, "trellis: this trellis was built without MPI, so its processes under mpirun cannot share a "
                           "campaign; use --shard I/N and `trellis sweep merge`, or build with MPI\n");
      return kUsage;
    }
  }
#endif
  return run_campaign(o);
}

}  // namespace trellis::cli
