#include "apps/trellis/sweep/run_table.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "apps/trellis/sweep/sampling.h"
#include "runtime/output_file.h"

namespace trellis::sweep {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kFixedColumnsBefore = 2;  // run, seed
constexpr std::size_t kFixedColumnsAfter = 3;   // status, error, wall_time_s

std::string quoted(const std::string& field) {
  if (field.find_first_of(",\"") == std::string::npos) return field;
  std::string out = "\"";
  for (char ch : field) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return out + "\"";
}

// One line per record: a field never holds a line end.
std::string one_line(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  std::replace(s.begin(), s.end(), '\r', ' ');
  return s;
}

template <class Int>
bool read_int(const std::string& s, Int& v) {
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && end == s.data() + s.size();
}

std::ifstream open_table(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw std::runtime_error("'" + path + "' is not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  return in;
}

struct RowPlace {
  std::int64_t index;
  std::streamoff offset;
  std::size_t length;  // with its line end
  std::size_t file;
};

// Offsets of every complete row of `path`, after checking its header is `header`.
std::vector<RowPlace> index_rows(const std::string& path, std::size_t file, const std::string& header) {
  std::ifstream in = open_table(path);
  std::string line;
  if (!std::getline(in, line) || line + "\n" != header)
    throw std::runtime_error("'" + path + "' is not this campaign's runs.csv (its header differs)");
  std::vector<RowPlace> rows;
  std::streamoff offset = static_cast<std::streamoff>(header.size());
  while (std::getline(in, line)) {
    if (in.eof()) break;  // a torn last line
    const auto comma = line.find(',');
    std::int64_t index = -1;
    if (comma == std::string::npos || !read_int(line.substr(0, comma), index) || index < 0)
      throw std::runtime_error("'" + path + "': a row does not start with a run index: '" + line.substr(0, 60) + "'");
    rows.push_back({index, offset, line.size() + 1, file});
    offset += static_cast<std::streamoff>(line.size() + 1);
  }
  return rows;
}

std::string read_at(std::ifstream& in, const RowPlace& r) {
  std::string text(r.length, '\0');
  in.seekg(r.offset);
  if (!in.read(text.data(), static_cast<std::streamsize>(r.length))) throw std::runtime_error("a table changed while it was read");
  return text;
}

// Streams a table to PATH.partial and renames it to PATH, every write checked.
class TableOutput {
 public:
  explicit TableOutput(const std::string& path) : path_(path), out_(partial_path(path), std::ios::binary | std::ios::trunc) {
    if (!out_) throw OutputError(partial_path(path), errno);
  }
  void write(const std::string& text) {
    if (!out_.write(text.data(), static_cast<std::streamsize>(text.size()))) throw OutputError(partial_path(path_), errno);
  }
  void commit() {
    out_.close();
    if (!out_) throw OutputError(partial_path(path_), errno);
    commit_partial(path_);
  }

 private:
  std::string path_;
  std::ofstream out_;
};

// The row without its last field (wall_time_s): what must agree between two executions of one run.
std::string without_wall_time(const std::string& line) { return line.substr(0, line.rfind(',')); }

}  // namespace

std::vector<std::string> run_table_header(const Campaign& c) {
  std::vector<std::string> h = {"run", "seed"};
  for (const VariedParam& v : c.vary) h.push_back(v.path);
  for (const std::string& m : c.metrics) h.push_back(m);
  for (const char* f : {"status", "error", "wall_time_s"}) h.push_back(f);
  return h;
}

std::string csv_line(const std::vector<std::string>& fields) {
  std::string line;
  for (std::size_t i = 0; i < fields.size(); ++i) line += (i ? "," : "") + quoted(one_line(fields[i]));
  return line + "\n";
}

std::string format_row(const RunRow& row) {
  std::vector<std::string> f = {std::to_string(row.index), std::to_string(row.seed)};
  f.insert(f.end(), row.values.begin(), row.values.end());
  f.insert(f.end(), row.metrics.begin(), row.metrics.end());
  f.push_back(row.completed ? "completed" : "failed");
  f.push_back(row.error);
  f.push_back(number_text(row.wall_time_s));
  return csv_line(f);
}

std::optional<std::vector<std::string>> split_csv_record(const std::string& line) {
  std::vector<std::string> fields(1);
  bool in_quotes = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (in_quotes) {
      if (ch != '"') fields.back() += ch;
      else if (i + 1 < line.size() && line[i + 1] == '"') fields.back() += line[++i];
      else in_quotes = false;
    } else if (ch == ',') {
      fields.emplace_back();
    } else if (ch == '"' && fields.back().empty()) {
      in_quotes = true;
    } else {
      fields.back() += ch;
    }
  }
  if (in_quotes) return std::nullopt;
  return fields;
}

std::optional<RunRow> parse_row(const std::string& line, const Campaign& c, std::string& why) {
  const auto fields = split_csv_record(line);
  const std::size_t expected = kFixedColumnsBefore + c.vary.size() + c.metrics.size() + kFixedColumnsAfter;
  if (!fields || fields->size() != expected) {
    why = "a row has " + (fields ? std::to_string(fields->size()) : std::string("broken quoting and no")) +
          " fields, the table " + std::to_string(expected);
    return std::nullopt;
  }
  const std::vector<std::string>& f = *fields;
  RunRow r;
  std::size_t i = 0;
  if (!read_int(f[i++], r.index) || r.index < 0 || !read_int(f[i++], r.seed)) {
    why = "a row's run index or seed is not a whole number";
    return std::nullopt;
  }
  r.values.assign(f.begin() + static_cast<std::ptrdiff_t>(i), f.begin() + static_cast<std::ptrdiff_t>(i + c.vary.size()));
  i += c.vary.size();
  r.metrics.assign(f.begin() + static_cast<std::ptrdiff_t>(i), f.begin() + static_cast<std::ptrdiff_t>(i + c.metrics.size()));
  i += c.metrics.size();
  if (f[i] != "completed" && f[i] != "failed") {
    why = "a row's status is '" + f[i] + "', not completed or failed";
    return std::nullopt;
  }
  r.completed = f[i++] == "completed";
  r.error = f[i++];
  r.wall_time_s = std::strtod(f[i].c_str(), nullptr);
  return r;
}

std::optional<double> metric_number(const std::string& text) {
  if (text.empty()) return std::nullopt;
  double v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return v;
}

ExistingTable read_existing_table(const std::string& path, const Campaign& c) {
  const std::string header = csv_line(run_table_header(c));
  ExistingTable t;
  t.done.assign(static_cast<std::size_t>(c.run_count()), 0);
  std::streamoff complete = static_cast<std::streamoff>(header.size());
  {
    std::ifstream in = open_table(path);
    std::string line;
    if (!std::getline(in, line) || line + "\n" != header)
      throw std::runtime_error("'" + path + "' is not this campaign's runs.csv (its header differs): was the campaign "
                               "file changed? Give another -o folder, or remove it");
    while (std::getline(in, line)) {
      if (in.eof()) break;  // torn: cut below
      std::string why;
      const auto row = parse_row(line, c, why);
      if (!row) throw std::runtime_error("'" + path + "': " + why);
      if (row->index >= c.run_count()) throw std::runtime_error("'" + path + "' holds run " + std::to_string(row->index) + ", beyond the campaign's runs");
      if (t.done[static_cast<std::size_t>(row->index)]) throw std::runtime_error("'" + path + "' holds run " + std::to_string(row->index) + " twice");
      t.done[static_cast<std::size_t>(row->index)] = 1;
      ++t.rows;
      complete += static_cast<std::streamoff>(line.size() + 1);
    }
  }
  std::error_code ec;
  if (static_cast<std::uintmax_t>(complete) != fs::file_size(path, ec)) {
    fs::resize_file(path, static_cast<std::uintmax_t>(complete), ec);
    if (ec) throw std::runtime_error("cannot cut the torn last row off '" + path + "': " + ec.message());
  }
  return t;
}

RunTableWriter::RunTableWriter(const std::string& path, const Campaign& c) : path_(path) {
  const bool exists = fs::exists(path);
  fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw OutputError(path, errno);
  if (!exists) append(csv_line(run_table_header(c)));
}

RunTableWriter::~RunTableWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void RunTableWriter::append(const std::string& line) {
  std::size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = ::write(fd_, line.data() + done, line.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw OutputError(path_, n < 0 ? errno : ENOSPC);
    done += static_cast<std::size_t>(n);
  }
}

void sort_table(const std::string& path) {
  std::string header;
  {
    std::ifstream in = open_table(path);
    std::getline(in, header);
    header += "\n";
  }
  std::vector<RowPlace> rows = index_rows(path, 0, header);
  std::stable_sort(rows.begin(), rows.end(), [](const RowPlace& a, const RowPlace& b) { return a.index < b.index; });
  std::ifstream in = open_table(path);
  TableOutput out(path);
  out.write(header);
  for (const RowPlace& r : rows) out.write(read_at(in, r));
  out.commit();
}

std::int64_t merge_tables(const std::vector<std::string>& inputs, const Campaign& c, const std::string& path) {
  const std::string header = csv_line(run_table_header(c));
  std::vector<RowPlace> rows;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    std::vector<RowPlace> more = index_rows(inputs[i], i, header);
    rows.insert(rows.end(), more.begin(), more.end());
  }
  std::stable_sort(rows.begin(), rows.end(), [](const RowPlace& a, const RowPlace& b) { return a.index < b.index; });
  std::vector<std::ifstream> files;
  for (const std::string& f : inputs) files.push_back(open_table(f));
  TableOutput out(path);
  out.write(header);
  std::string previous;
  std::int64_t count = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string text = read_at(files[rows[i].file], rows[i]);
    if (rows[i].index >= c.run_count()) throw std::runtime_error("'" + inputs[rows[i].file] + "' holds run " + std::to_string(rows[i].index) + ", beyond the campaign's runs");
    if (i > 0 && rows[i].index == rows[i - 1].index) {
      if (without_wall_time(text) != without_wall_time(previous))
        throw std::runtime_error("run " + std::to_string(rows[i].index) + " appears twice with different results");
      continue;  // the same run from two shards
    }
    out.write(text);
    previous = text;
    ++count;
  }
  out.commit();
  return count;
}

void for_each_row(const std::string& path, const Campaign& c, const std::function<void(const RunRow&)>& each) {
  const std::string header = csv_line(run_table_header(c));
  std::ifstream in = open_table(path);
  std::string line;
  if (!std::getline(in, line) || line + "\n" != header)
    throw std::runtime_error("'" + path + "' is not this campaign's runs.csv (its header differs)");
  while (std::getline(in, line)) {
    if (in.eof()) break;
    std::string why;
    const auto row = parse_row(line, c, why);
    if (!row) throw std::runtime_error("'" + path + "': " + why);
    each(*row);
  }
}

std::vector<std::pair<std::int64_t, double>> numeric_column(const std::string& path, const Campaign& c,
                                                            const std::string& column) {
  const std::vector<std::string> header = run_table_header(c);
  const auto at = std::find(header.begin(), header.end(), column);
  const auto i = static_cast<std::size_t>(at - header.begin());
  if (at == header.end() || i < kFixedColumnsBefore || i >= header.size() - kFixedColumnsAfter)
    throw std::runtime_error("the table has no varied parameter or metric '" + column + "'");
  std::vector<std::pair<std::int64_t, double>> values;
  for_each_row(path, c, [&](const RunRow& r) {
    if (!r.completed) return;
    const std::string& text = i < kFixedColumnsBefore + c.vary.size() ? r.values[i - kFixedColumnsBefore]
                                                                       : r.metrics[i - kFixedColumnsBefore - c.vary.size()];
    if (const auto v = metric_number(text)) values.emplace_back(r.index, *v);
  });
  return values;
}

}  // namespace trellis::sweep
