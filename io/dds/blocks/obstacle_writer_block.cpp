// dds.obstacle_writer: obstacles [x, y, vx, vy, r_safe] per slot as trellis_msgs/ObstacleArray (rt/obstacles):
// the simulated robot's perception (graphs/deploy/sim_robot.yaml). radius = r_safe - margin; absent slots
// (r_safe <= 0) are left out.

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "blocks/library/signal_layouts.h"
#include "io/dds/blocks/endpoints.h"
#include "runtime/registry.h"

namespace trellis::dds::blocks {
namespace {

class ObstacleWriterBlock final : public Block {
 public:
  ObstacleWriterBlock(const Params& p, Declarations& d)
      : settings_(resolve_domain(p)),
        topic_(topic_of(p)),
        qos_(qos_of(p)),
        margin_(p.real("margin")),
        frame_id_(p.text("frame_id")),
        prefix_(metric_prefix(topic_)) {
    obstacles_ = d.input("obstacles", layouts::obstacles(), "[x, y, vx, vy, r_safe] per slot; r_safe <= 0: absent");
    count_ = d.output("count", 1, "obstacles in the last message sent (-1: not sent)");
  }

  void check() const override {
    if (width(obstacles_) % 5 != 0)
      throw std::invalid_argument("the obstacles input must have 5 elements per slot, has " +
                                  std::to_string(width(obstacles_)));
    if (width(obstacles_) / 5 > static_cast<int>(msg::kMaxObstacles))
      throw std::invalid_argument("at most 64 obstacle slots (ObstacleArray's bound)");
  }

  void initialize() override {
    writer_.open(settings_, topic_, qos_);
    seq_reserve(msg_->obstacles, static_cast<std::uint32_t>(width(obstacles_) / 5));
    out(count_)[0] = -1.0;
  }

  void output(const Tick&) override {
    const auto y = in(obstacles_);
    const int slots = static_cast<int>(y.size()) / 5;
    std::uint32_t n = 0;
    bool finite = true;
    for (int i = 0; i < slots; ++i) {
      const double* s = y.data() + 5 * i;
      for (int k = 0; k < 5; ++k) finite = finite && std::isfinite(s[k]);
      if (!(s[4] > 0.0)) continue;
      msg::Obstacle& o = msg_->obstacles._buffer[n];
      o.id = static_cast<std::uint32_t>(i);
      o.x = s[0];
      o.y = s[1];
      o.vx = s[2];
      o.vy = s[3];
      o.radius = std::max(0.0, s[4] - margin_);
      ++n;
    }
    if (!finite) {
      ++skipped_;
      out(count_)[0] = -1.0;
      return;
    }
    msg_->obstacles._length = n;
    stamp_header(msg_->header, frame_id_);
    out(count_)[0] = writer_.write(msg_) ? static_cast<double>(n) : -1.0;
  }

  void report(MetricsReport& m) const override {
    m.set(prefix_ + "written", static_cast<std::int64_t>(writer_.stats().written));
    m.set(prefix_ + "skipped_non_finite", static_cast<std::int64_t>(skipped_));
  }

 private:
  DomainSettings settings_;
  std::string topic_;
  QosProfile qos_;
  double margin_;
  std::string frame_id_;
  std::string prefix_;
  BlockWriter<msg::ObstacleArray> writer_;
  Sample<msg::ObstacleArray> msg_;
  std::uint64_t skipped_ = 0;
  InputPort obstacles_;
  OutputPort count_;
};

BlockType obstacle_writer_type() {
  std::vector<ParamSpec> params = endpoint_params("obstacles", "default", "tracked obstacles (ObstacleArray)");
  params.push_back(param::real("margin", 0.5, "m", "radius = r_safe - margin (as dds.obstacle_reader's margin)")
                       .in(Interval::at_least(0)));
  params.push_back(param::text("frame_id", "map", "header.frame_id"));
  return {"dds.obstacle_writer",
          "Obstacle slots [x, y, vx, vy, r_safe] as an ObstacleArray on rt/obstacles.",
          "Each hit publishes the present slots (r_safe > 0) in slot order, id = slot, radius = max(0, r_safe - "
          "margin). A message with a non-finite value is not sent (counted). Width: 5 per slot, at most 64 slots.",
          std::move(params), factory_of<ObstacleWriterBlock>()};
}

TRELLIS_REGISTER_BLOCK(obstacle_writer_type());

}  // namespace
}  // namespace trellis::dds::blocks
