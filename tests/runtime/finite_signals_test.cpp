// The simulator stops a run at the first NaN or infinity a used output holds, naming the block and port; a port
// may declare +-inf (or NaN) as a value of its own (OutputDecl::may_be_infinite, may_be_nan).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "runtime/compiled_graph.h"
#include "runtime/registry.h"
#include "runtime/run.h"

namespace trellis {
namespace {

namespace fs = std::filesystem;

// y = 1 before t = 0.5 s, then `value` (finite: 2, inf, nan); `declares` what the port admits.
class EmitBlock final : public Block {
 public:
  EmitBlock(const Params& p, Declarations& d) {
    const std::string& value = p.text("value");
    value_ = value == "inf" ? std::numeric_limits<double>::infinity()
             : value == "nan" ? std::numeric_limits<double>::quiet_NaN()
                              : 2.0;
    y_ = d.output("y", 1, "1, then the value");
    if (p.text("declares") == "infinite") d.may_be_infinite(y_);
    if (p.text("declares") == "nan") d.may_be_nan(y_);
  }
  void output(const Tick& tick) override { out(y_)[0] = tick.t < 0.5 ? 1.0 : value_; }

 private:
  double value_ = 0.0;
  OutputPort y_;
};

TRELLIS_REGISTER_BLOCK((BlockType{"test.emit", "Test block that outputs 1, then a chosen value from t = 0.5 s.", "",
                                  {param::choice("value", "finite", {"finite", "inf", "nan"}, "the value from 0.5 s"),
                                   param::choice("declares", "none", {"none", "infinite", "nan"}, "what y admits")},
                                  factory_of<EmitBlock>()}));

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Runs `g` emitting `value` with `declares`, its y read as `use` says ("log", "wire", "metric", "none"); returns
// the error, empty when the run completed.
std::string run_emit(const std::string& value, const std::string& declares, const std::string& use) {
  std::string yaml = "clock: {base_period: 0.1, duration: 1}\nblocks:\n  g: {type: test.emit, params: {value: " + value +
                     ", declares: " + declares + "}}\n";
  if (use == "wire") yaml += "  twice: {type: math.gain, params: {k: 2}}\nwires: [g.y -> twice.u]\n";
  if (use == "log") yaml += "log: {signals: [g.y]}\n";
  if (use == "metric") yaml += "metrics: {peak: {signal: g.y, reduce: max}}\n";
  auto graph = compile_graph(load_graph_text(yaml, "inline.yaml", "."));
  const fs::path dir = fs::temp_directory_path() / ("trellis_finite_" + value + "_" + declares + "_" + use);
  fs::remove_all(dir);
  try {
    run_simulation(*graph, dir.string());
    return {};
  } catch (const RunError& e) {
    return e.what();
  }
}

TEST(FiniteSignals, AnInfiniteOutputStopsTheRunNamingBlockPortValueAndTime) {
  const std::string error = run_emit("inf", "none", "log");
  EXPECT_NE(error.find("block 'g' output 'y' = [inf] is not finite at t = 0.5 s"), std::string::npos) << error;
  const fs::path dir = fs::temp_directory_path() / "trellis_finite_inf_none_log";
  const std::string log = read_file(dir / "signals.csv");
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1 + 5) << "the header and ticks 0 .. 4, all finite: " << log;
  EXPECT_EQ(log.find("inf"), std::string::npos) << log;
  const std::string metrics = read_file(dir / "metrics.json");
  EXPECT_NE(metrics.find("\"status\": \"failed\""), std::string::npos) << metrics;
  EXPECT_NE(metrics.find("is not finite at t = 0.5 s"), std::string::npos) << metrics;
}

TEST(FiniteSignals, EveryWayOfUsingASignalIsChecked) {
  for (const char* use : {"log", "wire", "metric"}) {
    EXPECT_NE(run_emit("nan", "none", use).find("block 'g' output 'y' = [nan] is not finite"), std::string::npos) << use;
    EXPECT_NE(run_emit("inf", "none", use).find("block 'g' output 'y' = [inf] is not finite"), std::string::npos) << use;
    EXPECT_EQ(run_emit("finite", "none", use), "") << use;
  }
  EXPECT_EQ(run_emit("nan", "none", "none"), "") << "an output nothing reads may hold anything";
}

TEST(FiniteSignals, APortDeclaresWhichNonFiniteValuesItMayHold) {
  EXPECT_EQ(run_emit("inf", "infinite", "log"), "");
  EXPECT_NE(read_file(fs::temp_directory_path() / "trellis_finite_inf_infinite_log" / "signals.csv").find(",inf\n"),
            std::string::npos);
  EXPECT_NE(run_emit("nan", "infinite", "log").find("= [nan] is not finite"), std::string::npos)
      << "NaN stays an error where only infinity is a value";
  EXPECT_EQ(run_emit("nan", "nan", "wire"), "");
  EXPECT_NE(run_emit("inf", "nan", "wire").find("= [inf] is not finite"), std::string::npos);
}

}  // namespace
}  // namespace trellis
