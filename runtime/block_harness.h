#pragma once
// Drives one block outside a graph, for block-level unit tests: build it from YAML parameters exactly as the
// loader would (same checks, same errors), set its inputs, call its hooks, read its outputs and states.
//
//   BlockHarness b("math.rate_limiter", "{rising: 1, falling: 2}", {.period = 0.1, .input_widths = {{"u", 1}}});
//   b.initialize();
//   b.set_input("u", {5.0});
//   b.step(0.0);                      // output() then update(), as the scheduler does at a sample hit
//   EXPECT_DOUBLE_EQ(b.output("y")[0], 0.1);

#include <Eigen/Core>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "runtime/block.h"
#include "runtime/registry.h"

namespace trellis {

struct HarnessOptions {
  double period = 0.0;                    // what sample_period() returns (0: continuous)
  std::map<std::string, int> input_widths;  // widths of inputs declared with an inherited width
  std::uint64_t seed = 1;
  std::vector<std::string> unconnected;      // optional inputs left unwired: they read zeros, connected() is false
                                             // (0 wide if of inherited width and not in input_widths)
};

class BlockHarness {
 public:
  // Throws GraphError (with the parameter's position in `params_yaml`) when the parameters are invalid.
  BlockHarness(const std::string& type, const std::string& params_yaml = "{}", HarnessOptions options = {});
  ~BlockHarness();

  void set_input(const std::string& name, const std::vector<double>& value);
  Eigen::VectorXd output(const std::string& name) const;

  // The block's checks of resolved widths and sample times (the compiler runs them before a graph may start).
  void check() const { block_->check(); }
  void initialize() { block_->initialize(); }
  void output_at(double t, std::int64_t k = 0) { block_->output(Tick{t, k, true}); }
  void update_at(double t, std::int64_t k = 0) { block_->update(Tick{t, k, true}); }
  void step(double t, std::int64_t k = 0) {
    output_at(t, k);
    update_at(t, k);
  }
  // Continuous blocks: dx/dt at the current state and inputs.
  Eigen::VectorXd derivatives(double t);

  Eigen::Map<Eigen::VectorXd> continuous_state() { return {xc_.data(), static_cast<Eigen::Index>(xc_.size())}; }
  Eigen::Map<Eigen::VectorXd> discrete_state() { return {xd_.data(), static_cast<Eigen::Index>(xd_.size())}; }
  const Declarations& declarations() const { return decl_; }
  Block& block() { return *block_; }

 private:
  int input_index(const std::string& name) const;
  int output_index(const std::string& name) const;

  const BlockType* type_ = nullptr;
  std::vector<ParamValue> values_;
  Params params_;
  Declarations decl_;
  std::unique_ptr<Block> block_;
  std::vector<std::vector<double>> inputs_, outputs_;
  std::vector<double> xc_, dxc_, xd_;
};

}  // namespace trellis
