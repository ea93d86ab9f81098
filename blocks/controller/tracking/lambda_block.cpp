// control.lambda: the geometric lambda-scaling of Eqs. (15)-(20) (docs/paper.md D3).

#include <cmath>
#include <limits>

#include "blocks/controller/tracking/lambda_scaling.h"
#include "runtime/param_table.h"
#include "runtime/registry.h"

namespace trellis {
namespace {

class LambdaBlock final : public Block {
 public:
  LambdaBlock(const Params& p, Declarations& d) : enabled_(p.boolean("enabled")) {
    read_fields(p, params_);
    error_ = d.input("error", 3, "body-frame tracking error [x~_b (m), y~_b (m), psi~_b (rad)]");
    lambda_ = d.output("lambda", 1, "lambda of Eq. (19), >= 1 (1 when disabled)");
    V_ = d.output("V", 1, "unscaled Lyapunov function V of Eq. (20)");
    V_lambda_ = d.output("V_lambda", 1, "scaled Lyapunov function V_lambda of Eq. (15) at this lambda (<= c)");
    active_ = d.output("active", 1, "1 while V > c (the scaling acts), else 0");
  }

  void output(const Tick&) override {
    const auto e = in<3>(error_);
    const laws::BodyError err{e[0], e[1], e[2]};
    if (!enabled_) {
      const double V = laws::tracking_lyapunov(err);
      out(lambda_)[0] = 1.0;
      out(V_)[0] = V;
      out(V_lambda_)[0] = V;
      out(active_)[0] = 0.0;
      return;
    }
    const laws::LambdaScaling s = laws::lambda_scaling(err, params_);
    if (!std::isfinite(s.V)) {  // an unknown error: say so downstream rather than lambda = 1
      out(lambda_)[0] = out(V_)[0] = out(V_lambda_)[0] = std::numeric_limits<double>::quiet_NaN();
      out(active_)[0] = 0.0;
      return;
    }
    out(lambda_)[0] = s.lambda;
    out(V_)[0] = s.V;
    out(V_lambda_)[0] = s.V_lambda;
    out(active_)[0] = s.active ? 1.0 : 0.0;
  }

 private:
  laws::LambdaScalingParams params_;
  bool enabled_;
  InputPort error_;
  OutputPort lambda_, V_, V_lambda_, active_;
};

BlockType lambda_type() {
  std::vector<ParamSpec> params;
  append_param_specs<laws::LambdaScalingParams>(params);
  params.push_back(param::boolean("enabled", true, "false: lambda = 1 always (the unscaled law (6), Exp 1 and Exp 5)"));
  return {"control.lambda",
          "Geometric lambda-scaling of the tracking law, Eqs. (15)-(20).",
          "V = x~^2/2 + y~^2/2 + 1 - cos psi~ (Eq. (20)); lambda = 1 while V <= c, else the root (17) of V_lambda = c "
          "(Eq. (16)), so lambda is continuous at V = c and >= 1. Wire lambda into control.lyapunov to get the scaled "
          "law (18). Table III: c = 0.8 (simulation Exp 1 used 0.7). Stateless: a non-finite error gives NaN for lambda, "
          "V and V_lambda (active = 0), which control.lyapunov passes on as a NaN command.",
          std::move(params), factory_of<LambdaBlock>()};
}

TRELLIS_REGISTER_BLOCK(lambda_type());

}  // namespace
}  // namespace trellis
