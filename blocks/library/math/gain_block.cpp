// math.gain: y = K u. A 1x1 K scales a vector of any width; otherwise u has K's columns and y its rows.

#include "runtime/registry.h"

namespace trellis {
namespace {

class GainBlock final : public Block {
 public:
  GainBlock(const Params& p, Declarations& d) : k_(p.matrix("k")) {
    if (k_.size() == 0) throw ParamError("k", "is empty");
    scalar_ = k_.rows() == 1 && k_.cols() == 1;
    if (scalar_) {
      u_ = d.input("u", kInheritedWidth, "input");
      y_ = d.output_like("y", u_, "k u");
    } else {
      u_ = d.input("u", static_cast<int>(k_.cols()), "input (K's columns)");
      y_ = d.output("y", static_cast<int>(k_.rows()), "K u (K's rows)");
    }
  }
  void output(const Tick&) override {
    if (scalar_) out(y_) = k_(0, 0) * in(u_);
    else out(y_).noalias() = k_ * in(u_);
  }

 private:
  Eigen::MatrixXd k_;
  bool scalar_ = true;
  InputPort u_;
  OutputPort y_;
};

BlockType gain_type() {
  return {"math.gain",
          "y = K u (matrix or scalar gain).",
          "K is a list of rows. A single number scales an input of any width.",
          {param::matrix("k", Eigen::MatrixXd::Identity(1, 1), "", "gain: a number or a list of rows")},
          factory_of<GainBlock>()};
}

TRELLIS_REGISTER_BLOCK(gain_type());

}  // namespace
}  // namespace trellis
