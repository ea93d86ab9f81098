#pragma once
// signals.mcap: the logged signals as an MCAP file (runtime/mcap_writer.h) beside signals.csv, for Foxglove Studio
// and PlotJuggler. One channel per logged port, topic "/block/port" (e.g. "/controller/blend/u" for the port
// controller/blend.u, which the channel's metadata "port" names), JSON messages
// {"t": 1.25, "value": [0.5, -0.1]} with a jsonschema schema: t is the simulation time in seconds, value the
// logged elements in the order of the channel's metadata "columns" (their signals.csv column names). The log time
// of each message is the simulation time in nanoseconds (rounded to the nearest). Numbers are printed as CSV
// prints them, the shortest text that reads back to the same double; a NaN or infinite value, which JSON cannot
// hold, is null. Rows are those of signals.csv (every log.period). Writes are checked as CsvSignalLog's are.

#include <cstdint>
#include <string>
#include <vector>

#include "runtime/compiled_graph.h"
#include "runtime/mcap_writer.h"
#include "runtime/simulator.h"

namespace trellis {

class McapSignalLog final : public StepObserver {
 public:
  McapSignalLog(const CompiledGraph& graph, const std::string& path);  // throws OutputError
  void on_step(std::int64_t k, double t) override;  // throws OutputError when a chunk cannot be written
  void close();  // completes the file; throws OutputError

 private:
  struct Channel {
    std::uint16_t id = 0;
    std::vector<int> offsets;  // into CompiledGraph::signals, in value order
  };

  const CompiledGraph& graph_;
  std::vector<Channel> channels_;
  std::vector<char> message_;  // one message's JSON, sized for the widest channel
  McapWriter writer_;
};

}  // namespace trellis
