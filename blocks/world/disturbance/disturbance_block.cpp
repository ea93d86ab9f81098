// world.disturbance: a bounded, smooth, seeded matched disturbance d = [d_x, d_psi] for plant.unicycle's
// input d (Eq. (9), Assumption 1 (10)). The model is in blocks/world/disturbance/disturbance.h.

#include <optional>

#include "blocks/world/disturbance/disturbance.h"
#include "runtime/registry.h"

namespace trellis {
namespace {

laws::DisturbanceParams read_params(const Params& p) {
  laws::DisturbanceParams q;
  read_fields(p, q);
  throw_first(q.validate());
  return q;
}

class DisturbanceBlock final : public Block {
 public:
  DisturbanceBlock(const Params& p, Declarations& d) : params_(read_params(p)) {
    d_ = d.output("d", 2, "[d_x (m/s), d_psi (rad/s)], |d_x| <= sqrt(s C_d), |d_psi| <= sqrt((1 - s) C_d)");
    d.sample_time(SampleTime::continuous());
  }
  // The phases come from seed(), which is bound after construction.
  void initialize() override {
    model_.emplace(params_, seed());
    write(0.0);
  }
  void output(const Tick& tick) override { write(tick.t); }

 private:
  void write(double t) {
    const auto d = model_->at(t);
    out(d_)[0] = d[0];
    out(d_)[1] = d[1];
  }

  laws::DisturbanceParams params_;
  std::optional<laws::BoundedDisturbance> model_;
  OutputPort d_;
};

BlockType disturbance_type() {
  return {"world.disturbance",
          "Bounded smooth matched disturbance [d_x, d_psi] with ||d||^2 <= C_d (Eq. (9), Assumption 1), seeded.",
          "Per channel a sum of `components` sines with equal amplitudes A_i / M, frequencies log-uniform in "
          "[min_frequency, max_frequency] and uniform phases, drawn from the block's seed (graph seed and block "
          "name) with SplitMix64: d_i(t) = (A_i / M) sum_k sin(2 pi f_ik t + phi_ik), A_x = sqrt(surge_share C_d), "
          "A_psi = sqrt((1 - surge_share) C_d). So |d_i| <= A_i and ||d||^2 <= C_d at every t (Eq. (10)), d is "
          "smooth (|d_i'| <= 2 pi max_frequency A_i), and the same seed gives the same d(t). The RMS of d_i is "
          "A_i / sqrt(2 M). C_d mixes units as the paper's (10) does ((m/s)^2 + (rad/s)^2); the field suggests "
          "C_d ~ 0.1 (Sec. VI-B4). C_d = 0 gives d = 0. The sample time is continuous (a smooth input for the "
          "solver); set sample_time to hold it instead.",
          param_specs<laws::DisturbanceParams>(),
          factory_of<DisturbanceBlock>()};
}

TRELLIS_REGISTER_BLOCK(disturbance_type());

}  // namespace
}  // namespace trellis
