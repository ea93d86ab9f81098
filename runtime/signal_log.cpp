#include "runtime/signal_log.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "runtime/output_file.h"

namespace trellis {
namespace {

constexpr std::size_t kBufferBytes = 1 << 20;
constexpr std::size_t kMaxNumberChars = 32;

}  // namespace

CsvSignalLog::CsvSignalLog(const CompiledGraph& graph, const std::string& path)
    : graph_(graph), path_(path), buffer_(kBufferBytes) {
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) throw OutputError(path, errno);
  // The log has a buffer of its own: stdio's would only copy it, and allocate on the first write (in the loop).
  std::setvbuf(file_, nullptr, _IONBF, 0);
  std::string header = "time";
  for (const auto& c : graph_.log_columns) header += "," + c.name;
  header += "\n";
  // Buffered like the rows, so that a write error fails the run (and is recorded in metrics.json) rather than
  // its start.
  const std::size_t row_bound = (graph_.log_columns.size() + 1) * (kMaxNumberChars + 1) + 1;
  buffer_.resize(std::max(kBufferBytes, header.size() + row_bound));
  std::memcpy(buffer_.data(), header.data(), header.size());
  used_ = header.size();
}

CsvSignalLog::~CsvSignalLog() {
  if (file_ == nullptr) return;
  if (error_ == 0 && used_ > 0) std::fwrite(buffer_.data(), 1, used_, file_);
  std::fclose(file_);
}

void CsvSignalLog::write(const char* data, std::size_t size) {
  if (error_ != 0) throw OutputError(path_, error_);
  errno = 0;
  if (std::fwrite(data, 1, size, file_) != size || std::fflush(file_) != 0) {
    error_ = errno != 0 ? errno : EIO;
    throw OutputError(path_, error_);
  }
}

void CsvSignalLog::put(double v) {
  const auto [end, ec] = std::to_chars(buffer_.data() + used_, buffer_.data() + used_ + kMaxNumberChars, v);
  used_ = ec == std::errc() ? static_cast<std::size_t>(end - buffer_.data()) : used_;
}

void CsvSignalLog::on_step(std::int64_t k, double t) {
  if (k % graph_.log_every_ticks != 0) return;
  const std::size_t row_bound = (graph_.log_columns.size() + 1) * (kMaxNumberChars + 1) + 1;
  if (used_ + row_bound > buffer_.size()) flush();
  put(t);
  const double* signals = graph_.signals.data();
  for (const auto& c : graph_.log_columns) {
    buffer_[used_++] = ',';
    put(signals[c.offset]);
  }
  buffer_[used_++] = '\n';
  ++rows_;
  if (flush_every_rows_ > 0 && rows_ % flush_every_rows_ == 0) flush();
}

void CsvSignalLog::flush() {
  if (file_ == nullptr) return;
  const std::size_t size = used_;
  used_ = 0;
  write(buffer_.data(), size);
}

void CsvSignalLog::close() {
  if (file_ == nullptr) return;
  flush();
  std::FILE* file = file_;
  file_ = nullptr;
  if (std::fclose(file) != 0) {
    error_ = errno;
    throw OutputError(path_, error_);
  }
}

int SignalTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return static_cast<int>(i);
  return -1;
}

SignalTable read_signal_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  SignalTable table;
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error("'" + path + "' is empty");
  std::stringstream header(line);
  for (std::string name; std::getline(header, name, ',');) table.columns.push_back(name);
  table.data.assign(table.columns.size(), {});
  std::size_t row = 1;
  while (std::getline(in, line)) {
    ++row;
    std::size_t column = 0;
    const char* p = line.data();
    const char* end = line.data() + line.size();
    while (p <= end && column < table.columns.size()) {
      double v = 0.0;
      const auto [next, ec] = std::from_chars(p, end, v);
      if (ec != std::errc()) throw std::runtime_error(path + ":" + std::to_string(row) + ": not a number");
      table.data[column++].push_back(v);
      p = next + 1;
    }
    if (column != table.columns.size())
      throw std::runtime_error(path + ":" + std::to_string(row) + ": expected " + std::to_string(table.columns.size()) + " columns");
  }
  return table;
}

}  // namespace trellis
