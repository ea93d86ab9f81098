#pragma once
// The block contract. A block is configured once from its checked parameters, declaring its ports (name,
// width, direct feedthrough), its states and its sample time through `Declarations`; afterwards the scheduler
// calls its hooks with the inputs, outputs and states bound to contiguous runtime buffers. A block's computation
// is a function of time, inputs, states and parameters only (io/ blocks are the one exception: they talk to the
// outside world).
//
// Hooks, in the order the scheduler calls them:
//   check()        once when the graph is compiled, after widths and sample times are resolved and the block is
//                  bound: checks that depend on them (throw ParamError or std::invalid_argument; the loader
//                  reports it at the block, and `trellis check` sees it).
//   initialize()   once before tick 0: initial continuous and discrete states, and initial outputs if the block
//                  has no feedthrough (e.g. a unit delay's initial condition).
//   output(tick)   at every sample hit of the block (continuous blocks: every major step and, when they feed an
//                  integrated state, every solver evaluation). Writes outputs.
//   update(tick)   after all outputs of a major step, at sample hits: advances discrete states. It may use what
//                  output() of the same tick computed (control.nmpc keeps the plan its solve left in the solver's
//                  workspace); whatever carries over to the next tick is declared state, never a member that
//                  output() changes.
//   derivatives()  continuous blocks: writes d(state)/dt.
//   report(m)      after the run: block-level metrics (solver statistics and the like).
//   terminate()    after the run or when it is stopped: last actions (an io block sends its safe command).

#include <Eigen/Core>
#include <cassert>
#include <cstdint>
#include <string>
#include <vector>

#include "runtime/param.h"
#include "runtime/sample_time.h"
#include "runtime/signal_layout.h"

namespace trellis {

class MetricsReport;

struct InputPort {
  int index = -1;
};
struct OutputPort {
  int index = -1;
};

// Whether an input is read by output() (direct feedthrough) or only by update()/derivatives(). Only direct
// feedthrough inputs order blocks and can form algebraic loops.
enum class Feedthrough { Direct, None };

// A width that is taken from whatever is wired to the input.
inline constexpr int kInheritedWidth = -1;

struct InputDecl {
  std::string name;
  int width = 1;
  Feedthrough feedthrough = Feedthrough::Direct;
  bool optional = false;  // unconnected optional inputs read zeros
  std::string doc;
  SignalLayout layout;  // the header and record fields expected (unstructured: any vector of the width)
};

struct OutputDecl {
  std::string name;
  int width = 1;
  int width_of_input = -1;  // >= 0: the output has the (resolved) width and layout of that input
  std::string doc;
  SignalLayout layout;  // named fields and records (unstructured: a plain vector)
  // The simulator stops a run at the first NaN or infinity a block outputs (runtime/simulator.h), except what
  // the port declares as a legitimate value: +-inf (an age before the first sample, "no obstacle") or NaN (a
  // stamp or estimate that does not exist yet).
  bool may_be_infinite = false;
  bool may_be_nan = false;
};

// Time of a call. `k` is the major step index (in solver evaluations, the index of the step being integrated).
struct Tick {
  double t = 0.0;
  std::int64_t k = 0;
  bool major = true;
};

// What a block declares about itself while it is configured.
class Declarations {
 public:
  InputPort input(std::string name, int width, std::string doc, Feedthrough ft = Feedthrough::Direct);
  InputPort optional_input(std::string name, int width, std::string doc, Feedthrough ft = Feedthrough::Direct);
  OutputPort output(std::string name, int width, std::string doc);
  OutputPort output_like(std::string name, InputPort same_width_as, std::string doc);
  // Structured ports (runtime/signal_layout.h). An input expects this header and these record fields; with
  // records its width is inherited (a whole number of records), without them it is the header's size. The
  // compiler refuses a wire from an output of another layout. An output's width is its layout's.
  InputPort input(std::string name, SignalLayout expected, std::string doc, Feedthrough ft = Feedthrough::Direct);
  InputPort optional_input(std::string name, SignalLayout expected, std::string doc,
                           Feedthrough ft = Feedthrough::Direct);
  OutputPort output(std::string name, SignalLayout layout, std::string doc);
  // The output may hold +-inf, or NaN, as a meaningful value (OutputDecl); any other non-finite value stops a run.
  void may_be_infinite(OutputPort p) { outputs_[static_cast<std::size_t>(p.index)].may_be_infinite = true; }
  void may_be_nan(OutputPort p) { outputs_[static_cast<std::size_t>(p.index)].may_be_nan = true; }
  void continuous_states(int n) { continuous_states_ = n; }
  void discrete_states(int n) { discrete_states_ = n; }
  // As many discrete states as the (resolved) width of an input.
  void discrete_states_like(InputPort p) { discrete_states_of_input_ = p.index; }
  // The default sample time; unless `user_may_override` is false, YAML's `sample_time:` replaces it.
  void sample_time(SampleTime st, bool user_may_override = true) {
    sample_time_ = st;
    sample_time_overridable_ = user_may_override;
  }
  // A non-fatal remark shown by `trellis check` and `trellis run` (e.g. a stability guarantee given up).
  void warn(std::string message) { warnings_.push_back(std::move(message)); }
  // These inputs (of inherited width) must end up equally wide; the compiler reports it otherwise.
  void same_width(std::vector<InputPort> group) { same_width_groups_.push_back(std::move(group)); }

  const std::vector<InputDecl>& inputs() const { return inputs_; }
  const std::vector<OutputDecl>& outputs() const { return outputs_; }
  int continuous_states() const { return continuous_states_; }
  int discrete_states() const { return discrete_states_; }
  int discrete_states_of_input() const { return discrete_states_of_input_; }  // -1: fixed count
  SampleTime sample_time() const { return sample_time_; }
  bool sample_time_overridable() const { return sample_time_overridable_; }
  const std::vector<std::string>& warnings() const { return warnings_; }
  const std::vector<std::vector<InputPort>>& same_width_groups() const { return same_width_groups_; }

 private:
  std::vector<InputDecl> inputs_;
  std::vector<OutputDecl> outputs_;
  int continuous_states_ = 0;
  int discrete_states_ = 0;
  int discrete_states_of_input_ = -1;
  SampleTime sample_time_ = SampleTime::inherited();
  bool sample_time_overridable_ = true;
  std::vector<std::string> warnings_;
  std::vector<std::vector<InputPort>> same_width_groups_;
};

class Block {
 public:
  virtual ~Block() = default;
  Block(const Block&) = delete;
  Block& operator=(const Block&) = delete;

  virtual void check() const {}
  virtual void initialize() {}
  virtual void output(const Tick& tick) = 0;
  virtual void update(const Tick&) {}
  virtual void derivatives(const Tick&) {}
  virtual void report(MetricsReport&) const {}
  virtual void terminate() {}

  // The block's name in the graph ("controller/cbf"), e.g. to name its metrics in report().
  const std::string& name() const { return io_.name; }

 protected:
  Block() = default;

  Eigen::Map<const Eigen::VectorXd> in(InputPort p) const { return {io_.in[p.index], io_.in_width[p.index]}; }
  template <int N>
  Eigen::Map<const Eigen::Matrix<double, N, 1>> in(InputPort p) const {
    assert(io_.in_width[p.index] == N);
    return Eigen::Map<const Eigen::Matrix<double, N, 1>>(io_.in[p.index]);
  }
  double in_scalar(InputPort p) const { return io_.in[p.index][0]; }

  Eigen::Map<Eigen::VectorXd> out(OutputPort p) const { return {io_.out[p.index], io_.out_width[p.index]}; }
  template <int N>
  Eigen::Map<Eigen::Matrix<double, N, 1>> out(OutputPort p) const {
    assert(io_.out_width[p.index] == N);
    return Eigen::Map<Eigen::Matrix<double, N, 1>>(io_.out[p.index]);
  }

  int width(InputPort p) const { return io_.in_width[p.index]; }
  // The layout the input's wire carries, with the producer's record names (world.obstacles' Obs1, Moving2), once
  // the graph is compiled: for check() and initialize(), e.g. to find a record by name. Unstructured when the
  // input is unconnected or its producer declares no layout.
  const SignalLayout& layout(InputPort p) const { return io_.in_layout[p.index]; }
  int width(OutputPort p) const { return io_.out_width[p.index]; }
  bool connected(InputPort p) const { return io_.in_connected[p.index]; }

  // Continuous state, its derivative (write in derivatives()), and discrete state.
  Eigen::Map<Eigen::VectorXd> state() const { return {io_.xc, io_.nxc}; }
  Eigen::Map<Eigen::VectorXd> derivative() const { return {io_.dxc, io_.nxc}; }
  Eigen::Map<Eigen::VectorXd> discrete_state() const { return {io_.xd, io_.nxd}; }

  // The resolved sample period in seconds (0 for continuous and constant blocks).
  double sample_period() const { return io_.period; }
  // A seed for this block: the graph's seed mixed with the block's name, stable across runs and platforms.
  std::uint64_t seed() const { return io_.seed; }

 private:
  friend class BlockBinding;
  struct Io {
    std::vector<const double*> in;
    std::vector<int> in_width;
    std::vector<bool> in_connected;
    std::vector<SignalLayout> in_layout;
    std::vector<double*> out;
    std::vector<int> out_width;
    double* xc = nullptr;
    double* dxc = nullptr;
    int nxc = 0;
    double* xd = nullptr;
    int nxd = 0;
    double period = 0.0;
    std::uint64_t seed = 0;
    std::string name;
  };
  Io io_;
};

// Used by the graph compiler to attach a block to its buffers.
class BlockBinding {
 public:
  static void bind_input(Block& b, int index, const double* data, int width, bool connected);
  static void bind_input_layout(Block& b, int index, SignalLayout layout);
  static void bind_output(Block& b, int index, double* data, int width);
  static void bind_states(Block& b, double* xc, double* dxc, int nxc, double* xd, int nxd);
  static void bind_timing(Block& b, double period, std::uint64_t seed);
  static void bind_name(Block& b, std::string name);
  static void size_ports(Block& b, int inputs, int outputs);
};

}  // namespace trellis
