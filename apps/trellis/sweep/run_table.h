#pragma once
// runs.csv: one row per run (docs/campaigns.md, "What a campaign writes"), RFC 4180 CSV with a header:
//   run, seed, <each varied path>, <each collected metric>, status, error, wall_time_s
// Rows are appended in the order runs finish, each with one write(2), so that a campaign killed at any moment
// leaves every finished run on disk and at most one torn last line, which a resumption cuts off. When the
// campaign is complete the table is rewritten sorted by run index (through runs.csv.partial and a rename).
// wall_time_s is last, and the only column that differs between two executions of the same campaign.

#include <cstdint>
#include <functional>
#include <utility>
#include <optional>
#include <string>
#include <vector>

#include "apps/trellis/sweep/campaign.h"

namespace trellis::sweep {

struct RunRow {
  std::int64_t index = 0;
  std::uint64_t seed = 0;
  std::vector<std::string> values;   // of the varied parameters, as set
  std::vector<std::string> metrics;  // as numbers' text; "" where the run reported none (or null)
  bool completed = false;
  std::string error;                 // the first line of the failure
  double wall_time_s = 0;
};

std::vector<std::string> run_table_header(const Campaign& c);
std::string format_row(const RunRow& row);  // one CSV line, '\n' included
std::string csv_line(const std::vector<std::string>& fields);

// Splits one CSV record (without its line end); nothing when the quoting is broken.
std::optional<std::vector<std::string>> split_csv_record(const std::string& line);
// A row of `c`'s table; nothing, with the reason, when it is not one.
std::optional<RunRow> parse_row(const std::string& line, const Campaign& c, std::string& why);

// A metric's value in a row as a number; nothing for "" (no value).
std::optional<double> metric_number(const std::string& text);

// The rows already in `path` (a table of `c`), in file order; a torn last line (no line end) is cut off the file.
// Throws std::runtime_error when the file is not `c`'s table (another header, a malformed row, a run twice).
struct ExistingTable {
  std::vector<char> done;  // by run index
  std::int64_t rows = 0;
};
ExistingTable read_existing_table(const std::string& path, const Campaign& c);

// Appends rows with one checked write each; creates the file with its header when it does not exist.
class RunTableWriter {
 public:
  RunTableWriter(const std::string& path, const Campaign& c);  // throws OutputError
  ~RunTableWriter();
  RunTableWriter(const RunTableWriter&) = delete;
  RunTableWriter& operator=(const RunTableWriter&) = delete;
  void append(const std::string& line);  // throws OutputError

 private:
  std::string path_;
  int fd_ = -1;
};

// Rewrites the table sorted by run index, keeping each row's text; holds one offset per row, not the rows.
void sort_table(const std::string& path);

// Every row of one or more tables of `c` (shards), sorted by run index, into `path`; throws std::runtime_error
// on a foreign table or a run present twice with different results. Returns the number of rows.
std::int64_t merge_tables(const std::vector<std::string>& inputs, const Campaign& c, const std::string& path);

// The numbers of one column (a metric or a varied parameter) of a table's completed runs, with their run index;
// runs without a number there are left out. Reads the file once and keeps only this column.
std::vector<std::pair<std::int64_t, double>> numeric_column(const std::string& path, const Campaign& c,
                                                            const std::string& column);

// Calls `each` with every row of the table, in file order, holding one row at a time.
void for_each_row(const std::string& path, const Campaign& c, const std::function<void(const RunRow&)>& each);

}  // namespace trellis::sweep
