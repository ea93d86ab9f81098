#pragma once
// A campaign: one base graph run many times with parameters taken from grids and distributions, the metrics
// of every run collected, and pass/fail predicates counted (docs/campaigns.md, "The campaign file").
//
//   name: exp7_field_jitter                 # default: the file's stem
//   graph: ../exp7.yaml                     # relative to this file
//   params: [../params/cbf_table3.yaml]     # -p files, applied in order
//   set: {clock.duration: 120}              # overrides every run gets
//   seed: 2026                              # the campaign seed: run k's values and seed derive from it and k
//   samples: 200                            # random draws per grid point
//   seed_path: seed                         # the override that receives each run's derived seed ("": none)
//   vary:                                   # override path: grid or distribution
//     obstacles.static[0].x: {uniform: [9.5, 10.5]}
//     controller/tracker/lyap.k_x: {grid: [0.4, 0.6, 0.8]}
//   metrics: [min_obstacle_clearance, row_crossings]   # default: every metric the graph declares
//   pass: ["min_obstacle_clearance >= 0", "row_crossings == 0"]
//   worst: {min_obstacle_clearance: lowest}  # the runs to name (with the command that reproduces each)
//   worst_count: 5
//   keep_logs: 3                            # rerun the 3 worst of each with signals.csv and figures
//   plots: [{histogram: min_obstacle_clearance}, {scatter: [controller/tracker/lyap.k_x, max_abs_u]}]
//   run_timeout: 600                        # s of wall time before a run is stopped and recorded as failed

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "runtime/diagnostics.h"

namespace trellis::sweep {

// Where a varied parameter's values come from.
struct Distribution {
  enum class Kind { Grid, Uniform, Normal, Choice, Integer, Relative };
  Kind kind = Kind::Grid;
  std::vector<std::string> values;  // Grid, Choice: each value as YAML flow text
  double low = 0, high = 0;         // Uniform [low, high]; Normal bounds; Integer [low, high] (whole numbers)
  double mean = 0, std_dev = 0;     // Normal
  bool bounded = false;             // Normal: low/high apply
  int relative_to = -1;             // Relative: index of the varied parameter (numeric) this one adds to
  std::shared_ptr<Distribution> offset;  // Relative: what is added (any numeric kind but Relative)

  bool numeric() const { return kind != Kind::Grid && kind != Kind::Choice; }
};

struct VariedParam {
  std::string path;  // as --set takes it: "controller/tracker/lyap.k_x", "obstacles.static[0].x"
  Distribution distribution;
  SourceLoc loc;     // its key in the campaign file
};

struct Predicate {
  enum class Op { Less, LessEqual, Greater, GreaterEqual, Equal, NotEqual };
  std::string text;  // as written: "min_obstacle_clearance >= 0"
  std::string metric;
  Op op = Op::GreaterEqual;
  double threshold = 0;
  SourceLoc loc;

  bool holds(double value) const;
};

struct WorstRuns {
  std::string metric;
  bool lowest = true;  // the runs with the lowest values are the worst
};

struct CampaignPlot {
  enum class Kind { Histogram, Cdf, Scatter };
  Kind kind = Kind::Histogram;
  std::string x, y;  // Histogram/Cdf: x only; Scatter: a metric or varied path on each axis
  std::string file;  // PNG in the campaign folder
};

struct Campaign {
  std::string file;  // the campaign file as given
  std::string name;
  std::string graph;                     // resolved against the campaign file's folder
  std::vector<std::string> param_files;  // likewise
  std::vector<std::string> sets;         // "path=value", every run
  std::uint64_t seed = 0;
  std::int64_t samples = 1;
  std::string seed_path = "seed";
  std::vector<VariedParam> vary;
  std::vector<std::string> metrics;  // the collected ones, in column order
  std::vector<Predicate> pass;
  std::vector<WorstRuns> worst;
  int worst_count = 5;
  int keep_logs = 0;
  std::vector<CampaignPlot> plots;
  double run_timeout_s = 600;
  std::uint64_t fingerprint = 0;  // of the campaign file and every file the base graph reads
  std::vector<std::string> warnings;  // the base graph's, said once for the campaign

  // samples x the product of the grids' sizes; checked against overflow when loaded.
  std::int64_t run_count() const;
  // Whether the derived seed goes to seed_path (not when seed_path is "" or is itself varied).
  bool sets_derived_seed() const;
};

// What the command line adds to a campaign file: -p files and --set overrides for every run (after the file's),
// --samples in place of the file's `samples` (to try a campaign small first), and --graph in place of the file's
// base graph (a variant of it: another controller on the same scene, with the same draws). Part of the fingerprint.
struct CampaignOptions {
  std::vector<std::string> param_files;
  std::vector<std::string> sets;
  std::int64_t samples = 0;  // 0: the file's
  std::string graph;         // "": the file's; else as given (relative to the working directory)
};

// Reads and checks a campaign file: its keys, the distributions, that the base graph loads and compiles with
// every varied path at a representative value and at each end of its range (each grid and choice value), and
// that every named metric is one the graph reports. Throws GraphError with every problem at file:line:column.
Campaign load_campaign(const std::string& path, const CampaignOptions& options = {});

}  // namespace trellis::sweep
