#include "apps/trellis/sweep/run_one.h"

#include <chrono>
#include <cmath>

#include "apps/trellis/sweep/sampling.h"
#include "runtime/compiled_graph.h"
#include "runtime/graph_spec.h"
#include "runtime/run.h"

namespace trellis::sweep {
namespace {

std::string first_line(const std::string& s) { return s.substr(0, s.find('\n')); }

std::string metric_text(const MetricsReport::Value* v) {
  if (v == nullptr) return "";
  if (const auto* d = std::get_if<double>(v)) return std::isfinite(*d) ? number_text(*d) : "";
  if (const auto* n = std::get_if<std::int64_t>(v)) return std::to_string(*n);
  return "";
}

std::string shell_quoted(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+=./:,@") ==
                        std::string::npos) {
    return s;
  }
  std::string out = "'";
  for (char ch : s) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

}  // namespace

RunRow failed_run(const Campaign& c, std::int64_t k, const std::string& why, double wall_time_s) {
  RunRow r;
  r.index = k;
  r.seed = run_seed(c.seed, k);
  r.values = values_of_run(c, k);
  r.metrics.assign(c.metrics.size(), "");
  r.error = first_line(why);
  r.wall_time_s = wall_time_s;
  return r;
}

RunRow execute_run(const Campaign& c, std::int64_t k) {
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  try {
    auto graph = compile_graph(load_graph(c.graph, LoadOptions{c.param_files, assignments_of_run(c, k)}));
    const RunResult result = run_for_metrics(*graph);
    RunRow r = failed_run(c, k, "", 0);
    r.completed = true;
    for (std::size_t i = 0; i < c.metrics.size(); ++i) r.metrics[i] = metric_text(result.metrics.find(c.metrics[i]));
    r.wall_time_s = elapsed();
    return r;
  } catch (const GraphError& e) {
    return failed_run(c, k, e.diagnostics().empty() ? e.what() : e.diagnostics().front().str(), elapsed());
  } catch (const std::exception& e) {
    return failed_run(c, k, e.what(), elapsed());
  }
}

std::string reproduce_command(const Campaign& c, std::int64_t k) {
  std::string cmd = "trellis run " + shell_quoted(c.graph);
  for (const std::string& f : c.param_files) cmd += " -p " + shell_quoted(f);
  for (const std::string& s : assignments_of_run(c, k)) cmd += " --set " + shell_quoted(s);
  return cmd;
}

}  // namespace trellis::sweep
