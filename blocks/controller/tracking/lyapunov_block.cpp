// control.lyapunov: the Lyapunov tracking law, Eq. (6) (erratum 1), and its lambda-scaled form, Eq. (18).
// At load time it reports which stability guarantee the gains keep (PAPER-NOTES open point 7; docs/paper.md D2).

#include "blocks/controller/tracking/lambda_scaling.h"
#include "blocks/controller/tracking/lyapunov.h"
#include "runtime/param_table.h"
#include "runtime/registry.h"

namespace trellis {
namespace {

class LyapunovBlock final : public Block {
 public:
  LyapunovBlock(const Params& p, Declarations& d) {
    read_fields(p, gains_);
    laws::LambdaScalingParams scaling;
    scaling.c = p.real("guarantee_c");
    const std::vector<double>& w = p.vector("guarantee_error");
    const laws::GainGuaranteeReport report =
        laws::check_gain_guarantees(gains_, scaling, laws::BodyError{w[0], w[1], w[2]});
    if (!report.all_hold()) d.warn(report.text);

    error_ = d.input("error", 3, "body-frame tracking error [x~_b (m), y~_b (m), psi~_b (rad)]");
    rates_ = d.input("rates", 2, "feed-forward [u_d (m/s), r_d (rad/s)] of the moving reference");
    lambda_ = d.optional_input("lambda", 1, "lambda of Eq. (19) (>= 1); 1 when unconnected, giving law (6)");
    u_ = d.output("u", 2, "tracking command [u (m/s), r (rad/s)]: u_lambda of Eq. (18), u_c of Eq. (6) at lambda = 1");
  }

  void output(const Tick&) override {
    const auto e = in<3>(error_);
    const auto ff = in<2>(rates_);
    const double lambda = connected(lambda_) ? in_scalar(lambda_) : 1.0;
    const laws::VelocityCommand u = laws::scaled_tracking_law(laws::BodyError{e[0], e[1], e[2]},
                                                              laws::ReferenceRates{ff[0], ff[1]}, gains_, lambda);
    out<2>(u_) = Eigen::Vector2d(u.u, u.r);
  }

 private:
  laws::TrackingGains gains_;
  InputPort error_, rates_, lambda_;
  OutputPort u_;
};

BlockType lyapunov_type() {
  std::vector<ParamSpec> params;
  append_param_specs<laws::TrackingGains>(params);
  params.push_back(param::real("guarantee_c", 0.8, "",
                               "level c of the lambda scaling this law runs with; used only for the load-time "
                               "gain-guarantee report (Theorem 2)")
                       .in(Interval::above(0)));
  params.push_back(param::vector("guarantee_error", {10.0, 0.0, 0.0}, "m, m, rad",
                                 "worst tracking error of interest [x~_b, y~_b, psi~_b] for the gain-guarantee report")
                       .size(3));
  return {"control.lyapunov",
          "Lyapunov tracking law, Eq. (6) with erratum 1, lambda-scaled as in Eq. (18).",
          "u = u_d cos psi~ + k_x x~ / lambda, r = r_d + k_psi sin psi~ / lambda^2 + y~ u_d / lambda (Eq. (18); "
          "lambda = 1 gives Eq. (6), whose third yaw term is y~_b u_d, not the printed ydot_b u_d: docs/paper.md D1). "
          "With lambda from control.lambda, |u| <= |u_d| + k_x sqrt(2c) and |r| <= |r_d| + sqrt(2c (k_psi^2 + u_d^2)) "
          "(D4). At load time the gains are checked against Theorems 1 and 2 for guarantee_c and guarantee_error, "
          "and a warning says which guarantee is given up (Table III's k_x = 0.6 gives up the printed Theorem 2 for "
          "1 < lambda <= 1.71; the re-derived condition holds: D2). Table III: k_x = 0.6, k_psi = 1.7. Stateless: "
          "non-finite inputs give a non-finite command.",
          std::move(params), factory_of<LyapunovBlock>()};
}

TRELLIS_REGISTER_BLOCK(lyapunov_type());

}  // namespace
}  // namespace trellis
