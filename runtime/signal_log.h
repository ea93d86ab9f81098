#pragma once
// signals.csv: time plus one column per logged element, header "block.port[i]". Rows are formatted with the
// shortest representation that reads back to the same double, into a fixed buffer (no allocation per row),
// so the same run gives the same bytes. Every write is checked: the first failure throws OutputError
// (runtime/output_file.h) naming the file and the OS error, and nothing more is written after it.

#include <cstdio>
#include <string>
#include <vector>

#include "runtime/compiled_graph.h"
#include "runtime/simulator.h"

namespace trellis {

class CsvSignalLog final : public StepObserver {
 public:
  CsvSignalLog(const CompiledGraph& graph, const std::string& path);  // throws OutputError
  ~CsvSignalLog() override;  // closes the file, writing what is buffered unless a write failed (never throws)
  CsvSignalLog(const CsvSignalLog&) = delete;
  CsvSignalLog& operator=(const CsvSignalLog&) = delete;

  void on_step(std::int64_t k, double t) override;
  void flush();  // writes what is buffered; throws OutputError
  void close();  // flushes and closes; throws OutputError (also the error of an earlier write)
  // Also flush every `rows` rows (0: only when the buffer fills), so that a process killed without warning loses
  // at most that much of its log. Deployment sets it to about a second.
  void flush_every(std::int64_t rows) { flush_every_rows_ = rows; }
  std::int64_t rows() const { return rows_; }

 private:
  void put(double v);
  void write(const char* data, std::size_t size);

  const CompiledGraph& graph_;
  std::string path_;
  std::FILE* file_ = nullptr;
  std::vector<char> buffer_;
  std::size_t used_ = 0;
  std::int64_t rows_ = 0;
  std::int64_t flush_every_rows_ = 0;
  int error_ = 0;  // errno of the first failed write
};

// Reads a signals.csv back: column names and rows (for plots and tests).
struct SignalTable {
  std::vector<std::string> columns;       // "time", then "block.port[i]"
  std::vector<std::vector<double>> data;  // one vector per column
  int column(const std::string& name) const;  // -1 when absent
};
SignalTable read_signal_csv(const std::string& path);

}  // namespace trellis
