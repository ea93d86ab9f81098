#include "apps/trellis/sweep/summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "apps/trellis/sweep/run_one.h"
#include "apps/trellis/sweep/run_table.h"
#include "apps/trellis/sweep/sampling.h"
#include "runtime/percentile.h"
#include "runtime/text_util.h"

namespace trellis::sweep {
namespace {

std::string json_number(double v) { return std::isfinite(v) ? number_text(v) : "null"; }

std::string metric_statistics(std::vector<double> v) {
  if (v.empty()) return "{\"count\": 0}";
  double sum = 0;
  for (double x : v) sum += x;
  const double mean = sum / static_cast<double>(v.size());
  double squares = 0;
  for (double x : v) squares += (x - mean) * (x - mean);
  const double std_dev = v.size() > 1 ? std::sqrt(squares / static_cast<double>(v.size() - 1)) : 0.0;
  std::string s = "{\"count\": " + std::to_string(v.size()) + ", \"mean\": " + json_number(mean) +
                  ", \"std\": " + json_number(std_dev) + ", \"min\": " + json_number(*std::min_element(v.begin(), v.end()));
  for (const auto& [name, p] : std::vector<std::pair<const char*, double>>{
           {"q01", 0.01}, {"q05", 0.05}, {"q50", 0.5}, {"q95", 0.95}, {"q99", 0.99}}) {
    s += ", \"" + std::string(name) + "\": " + json_number(percentile(v, p));
  }
  return s + ", \"max\": " + json_number(*std::max_element(v.begin(), v.end())) + "}";
}

std::string interval_json(std::int64_t failures, std::int64_t n) {
  const auto [low, high] = wilson_interval(failures, n);
  return "[" + json_number(low) + ", " + json_number(high) + "]";
}

}  // namespace

std::pair<double, double> wilson_interval(std::int64_t failures, std::int64_t n) {
  if (n <= 0) return {0.0, 1.0};
  constexpr double z = 1.959963984540054;  // the 97.5 % quantile of the standard normal
  const double nn = static_cast<double>(n);
  const double p = static_cast<double>(failures) / nn;
  const double centre = (p + z * z / (2 * nn)) / (1 + z * z / nn);
  const double half = z / (1 + z * z / nn) * std::sqrt(p * (1 - p) / nn + z * z / (4 * nn * nn));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

CampaignSummary summarize(const Campaign& c, const std::string& table, std::int64_t runs_expected) {
  CampaignSummary s;
  struct PredicateCount {
    std::int64_t evaluated = 0, failures = 0;
  };
  std::vector<PredicateCount> counts(c.pass.size());
  std::vector<std::size_t> predicate_column(c.pass.size());
  for (std::size_t p = 0; p < c.pass.size(); ++p)
    predicate_column[p] = static_cast<std::size_t>(std::find(c.metrics.begin(), c.metrics.end(), c.pass[p].metric) - c.metrics.begin());
  std::vector<std::pair<std::int64_t, std::string>> first_failures;
  std::map<std::string, std::int64_t> errors;
  for_each_row(table, c, [&](const RunRow& r) {
    ++s.runs;
    if (!r.completed) {
      ++s.failed;
      ++errors[r.error];
      if (first_failures.size() < 20) first_failures.emplace_back(r.index, r.error);
      return;
    }
    ++s.completed;
    bool any = false;
    for (std::size_t p = 0; p < c.pass.size(); ++p) {
      const auto v = metric_number(r.metrics[predicate_column[p]]);
      if (!v) continue;
      ++counts[p].evaluated;
      if (!c.pass[p].holds(*v)) {
        ++counts[p].failures;
        any = true;
      }
    }
    if (any) ++s.predicate_failures;
  });

  std::string j = "{\n  \"campaign\": " + json_quoted(c.name) + ",\n  \"graph\": " + json_quoted(c.graph) +
                  ",\n  \"seed\": " + std::to_string(c.seed) + ",\n  \"runs_expected\": " + std::to_string(runs_expected) +
                  ",\n  \"runs\": " + std::to_string(s.runs) + ",\n  \"completed\": " + std::to_string(s.completed) +
                  ",\n  \"failed\": " + std::to_string(s.failed) + ",\n  \"metrics\": {";
  for (std::size_t m = 0; m < c.metrics.size(); ++m) {
    std::vector<double> values;
    for (const auto& [k, v] : numeric_column(table, c, c.metrics[m])) values.push_back(v);
    j += std::string(m ? "," : "") + "\n    " + json_quoted(c.metrics[m]) + ": " + metric_statistics(std::move(values));
  }
  j += "\n  },\n  \"predicates\": [";
  for (std::size_t p = 0; p < c.pass.size(); ++p) {
    const PredicateCount& n = counts[p];
    j += std::string(p ? "," : "") + "\n    {\"predicate\": " + json_quoted(c.pass[p].text) +
         ", \"evaluated\": " + std::to_string(n.evaluated) + ", \"failures\": " + std::to_string(n.failures) +
         ", \"rate\": " + (n.evaluated ? json_number(static_cast<double>(n.failures) / static_cast<double>(n.evaluated)) : "null") +
         ", \"ci95\": " + interval_json(n.failures, n.evaluated) +
         ", \"not_evaluated\": " + std::to_string(s.runs - n.evaluated) + "}";
  }
  j += "\n  ],\n  \"any_predicate\": {\"failures\": " + std::to_string(s.predicate_failures) +
       ", \"of_completed\": " + std::to_string(s.completed) + ", \"rate\": " +
       (s.completed ? json_number(static_cast<double>(s.predicate_failures) / static_cast<double>(s.completed)) : "null") +
       ", \"ci95\": " + interval_json(s.predicate_failures, s.completed) + "},\n  \"errors\": [";
  std::size_t e = 0;
  for (const auto& [text, n] : errors)
    j += std::string(e++ ? "," : "") + "\n    {\"error\": " + json_quoted(text) + ", \"runs\": " + std::to_string(n) + "}";
  j += "\n  ],\n  \"first_failed_runs\": [";
  for (std::size_t i = 0; i < first_failures.size(); ++i)
    j += std::string(i ? ", " : "") + std::to_string(first_failures[i].first);
  j += "],\n  \"worst\": [";
  for (std::size_t w = 0; w < c.worst.size(); ++w) {
    std::vector<std::pair<std::int64_t, double>> values = numeric_column(table, c, c.worst[w].metric);
    const bool lowest = c.worst[w].lowest;
    // Worst first; ties by run index, so that the list does not depend on the table's order.
    std::stable_sort(values.begin(), values.end(), [&](const auto& a, const auto& b) {
      if (a.second != b.second) return lowest ? a.second < b.second : a.second > b.second;
      return a.first < b.first;
    });
    values.resize(std::min(values.size(), static_cast<std::size_t>(c.worst_count)));
    s.worst.push_back({c.worst[w].metric, values});
    j += std::string(w ? "," : "") + "\n    {\"metric\": " + json_quoted(c.worst[w].metric) + ", \"order\": \"" +
         (lowest ? "lowest" : "highest") + "\", \"runs\": [";
    for (std::size_t i = 0; i < values.size(); ++i) {
      j += std::string(i ? "," : "") + "\n      {\"run\": " + std::to_string(values[i].first) + ", \"value\": " +
           json_number(values[i].second) + ", \"command\": " + json_quoted(reproduce_command(c, values[i].first)) + "}";
    }
    j += "\n    ]}";
  }
  j += "\n  ]\n}\n";
  s.json = std::move(j);
  return s;
}

}  // namespace trellis::sweep
