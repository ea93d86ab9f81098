// runs.csv keeps every finished run through a kill (a torn last line is cut on resumption), reads back exactly,
// sorts and merges by run index; the summary's interval is Wilson's.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "apps/trellis/sweep/run_table.h"
#include "apps/trellis/sweep/summary.h"

namespace {

namespace fs = std::filesystem;
using namespace trellis::sweep;

Campaign two_column_campaign() {
  Campaign c;
  Distribution d;
  d.kind = Distribution::Kind::Grid;
  d.values = {"[1, 2]", "{x: 1}", "3", "4"};
  c.vary = {{"a.list", d, {}}};
  c.metrics = {"m"};
  return c;
}

RunRow row(std::int64_t k, const std::string& value, const std::string& metric, bool completed, const std::string& error = "") {
  RunRow r;
  r.index = k;
  r.seed = 1000 + static_cast<std::uint64_t>(k);
  r.values = {value};
  r.metrics = {metric};
  r.completed = completed;
  r.error = error;
  r.wall_time_s = 0.25;
  return r;
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string fresh(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("trellis_run_table_" + std::to_string(::getpid()) + "_" + name + ".csv");
  fs::remove(p);
  return p.string();
}

TEST(RunTable, RowsReadBackExactlyWithCommasQuotesAndLineEnds) {
  const Campaign c = two_column_campaign();
  const RunRow r = row(3, "[1, 2]", "-0.25", false, "at t = 1 s: \"x\", then\nmore");
  const std::string line = format_row(r);
  EXPECT_EQ(line, "3,1003,\"[1, 2]\",-0.25,failed,\"at t = 1 s: \"\"x\"\", then more\",0.25\n");
  std::string why;
  const auto back = parse_row(line.substr(0, line.size() - 1), c, why);
  ASSERT_TRUE(back) << why;
  EXPECT_EQ(back->index, 3);
  EXPECT_EQ(back->seed, 1003u);
  EXPECT_EQ(back->values[0], "[1, 2]");
  EXPECT_EQ(back->metrics[0], "-0.25");
  EXPECT_FALSE(back->completed);
  EXPECT_EQ(back->error, "at t = 1 s: \"x\", then more");
  EXPECT_FALSE(parse_row("3,1003,\"[1, 2],-0.25,failed,,0.25", c, why));  // broken quoting
  EXPECT_FALSE(parse_row("3,1003,4,-0.25,done,,0.25", c, why));
}

TEST(RunTable, AResumptionCutsATornLastRowAndKnowsTheFinishedRuns) {
  const Campaign c = two_column_campaign();
  const std::string path = fresh("torn");
  {
    RunTableWriter w(path, c);
    w.append(format_row(row(2, "3", "1.5", true)));
    w.append(format_row(row(0, "[1, 2]", "", false, "boom")));
  }
  const auto complete_size = fs::file_size(path);
  std::ofstream(path, std::ios::app) << "1,1001,\"{x: 1}\",0.";  // killed in the middle of a write
  const ExistingTable t = read_existing_table(path, c);
  EXPECT_EQ(t.rows, 2);
  EXPECT_EQ(t.done, (std::vector<char>{1, 0, 1, 0}));
  EXPECT_EQ(fs::file_size(path), complete_size);
  // A run twice, or a table of another campaign, is refused.
  std::ofstream(path, std::ios::app) << format_row(row(2, "3", "1.5", true));
  EXPECT_THROW(read_existing_table(path, c), std::runtime_error);
  Campaign other = c;
  other.metrics = {"m", "n"};
  EXPECT_THROW(read_existing_table(path, other), std::runtime_error);
}

TEST(RunTable, SortingAndMergingOrderRowsByRunIndex) {
  const Campaign c = two_column_campaign();
  const std::string a = fresh("shard_a"), b = fresh("shard_b"), merged = fresh("merged");
  {
    RunTableWriter wa(a, c), wb(b, c);
    wa.append(format_row(row(2, "3", "2", true)));
    wa.append(format_row(row(0, "[1, 2]", "0", true)));
    wb.append(format_row(row(3, "4", "3", true)));
    wb.append(format_row(row(1, "{x: 1}", "1", true)));
    wb.append(format_row(row(0, "[1, 2]", "0", true)));  // the same run in two shards, the same result
  }
  EXPECT_EQ(merge_tables({a, b}, c, merged), 4);
  const std::string header = csv_line(run_table_header(c));
  EXPECT_EQ(read(merged), header + format_row(row(0, "[1, 2]", "0", true)) + format_row(row(1, "{x: 1}", "1", true)) +
                              format_row(row(2, "3", "2", true)) + format_row(row(3, "4", "3", true)));
  sort_table(a);
  EXPECT_EQ(read(a), header + format_row(row(0, "[1, 2]", "0", true)) + format_row(row(2, "3", "2", true)));
  {
    RunTableWriter wb(b, c);
    wb.append(format_row(row(2, "3", "2.5", true)));  // run 2 again, with another result
  }
  EXPECT_THROW(merge_tables({a, b}, c, merged), std::runtime_error);
}

TEST(Summary, WilsonIntervalsMatchTheirFormula) {
  auto [low, high] = wilson_interval(0, 10);
  EXPECT_NEAR(low, 0.0, 1e-12);
  EXPECT_NEAR(high, 0.27753279, 1e-7);
  std::tie(low, high) = wilson_interval(5, 10);
  EXPECT_NEAR(low, 0.23659309, 1e-7);
  EXPECT_NEAR(high, 0.76340691, 1e-7);
  std::tie(low, high) = wilson_interval(0, 0);
  EXPECT_EQ(low, 0.0);
  EXPECT_EQ(high, 1.0);
}

}  // namespace
