// dds.obstacle_reader: obstacles from perception (trellis_msgs/ObstacleArray on rt/obstacles), standing in for the
// simulated world.obstacles named `obstacles`: the same output, 5 per slot [x, y, vx, vy, r_safe] for a fixed
// capacity, unused slots absent (r_safe = 0). r_safe = radius + margin (the message carries the obstacle's own
// radius). A message with a non-finite or out-of-range obstacle, or with more obstacles than the capacity, is
// rejected whole and counted; the last valid list is held (or cleared, by choice) and ages until stale.

#include "blocks/library/signal_layouts.h"
#include "io/dds/blocks/endpoints.h"
#include "runtime/registry.h"

namespace trellis::dds::blocks {
namespace {

class ObstacleReaderBlock final : public HeldSampleReaderBlock {
 public:
  ObstacleReaderBlock(const Params& p, Declarations& d)
      : settings_(resolve_domain(p)),
        topic_(topic_of(p)),
        qos_(qos_of(p)),
        capacity_(static_cast<int>(p.integer("capacity"))),
        margin_(p.real("margin")),
        clear_when_stale_(p.text("on_stale") == "clear"),
        max_delay_(p.real("max_delay")),
        prefix_(metric_prefix(topic_)) {
    limits_.max_abs_xy = p.real("max_abs_xy");
    limits_.max_speed = p.real("max_speed");
    limits_.max_radius = p.real("max_radius");
    held_.deadline_s = p.real("deadline");
    value_.assign(static_cast<std::size_t>(5 * capacity_), 0.0);
    obstacles_ = d.output("obstacles", layouts::obstacle_slots(capacity_),
                          "[x (m), y (m), vx (m/s), vy (m/s), r_safe (m)] per slot; r_safe = 0: absent");
    count_ = d.output("count", 1, "number of present obstacles");
    declare_status_outputs(d, "list", "messages rejected so far");
  }

  void initialize() override {
    reader_.open(settings_, topic_, qos_);
    write_outputs(failsafe::kInf);
  }

  void output(const Tick& tick) override {
    TakeInfo info;
    if (reader_.poll(msg_, info)) accept(info);
    const double now = monotonic_s();
    const double age = held_.age(now);
    write_outputs(age);
    held_.tick(!held_.fresh(now), tick.t);
  }

  void report(MetricsReport& m) const override { held_.report(m, prefix_, reader_.errors()); }

 private:
  void accept(const TakeInfo& info) {
    const auto list = seq_view(msg_.get().obstacles);
    failsafe::Verdict v = failsafe::Verdict::accepted;
    if (list.size() > static_cast<std::size_t>(capacity_)) v = failsafe::Verdict::malformed;
    for (std::size_t i = 0; i < list.size() && v == failsafe::Verdict::accepted; ++i) {
      const msg::Obstacle& o = list[i];
      v = failsafe::check_obstacle(o.x, o.y, o.vx, o.vy, o.radius, limits_);
    }
    if (v == failsafe::Verdict::accepted)
      v = failsafe::check_delay(stamp_seconds(msg_.get().header), 1e-9 * static_cast<double>(ros_now_ns()),
                                max_delay_);
    if (!held_.arrive(v, seconds_of(info.received))) return;
    std::fill(value_.begin(), value_.end(), 0.0);
    count_value_ = 0;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const msg::Obstacle& o = list[i];
      double* slot = value_.data() + 5 * i;
      slot[0] = o.x;
      slot[1] = o.y;
      slot[2] = o.vx;
      slot[3] = o.vy;
      slot[4] = o.radius + margin_;
      if (slot[4] > 0.0) ++count_value_;
    }
  }

  void write_outputs(double age) {
    const bool fresh = write_status_outputs(age);
    auto y = out(obstacles_);
    if (!fresh && clear_when_stale_) {
      y.setZero();
      out(count_)[0] = 0.0;
    } else {
      y = Eigen::Map<const Eigen::VectorXd>(value_.data(), static_cast<Eigen::Index>(value_.size()));
      out(count_)[0] = count_value_;
    }
  }

  DomainSettings settings_;
  std::string topic_;
  QosProfile qos_;
  int capacity_;
  double margin_;
  bool clear_when_stale_;
  double max_delay_;
  std::string prefix_;
  failsafe::ObstacleLimits limits_;
  std::vector<double> value_;
  int count_value_ = 0;
  BlockReader<msg::ObstacleArray> reader_;
  Sample<msg::ObstacleArray> msg_{msg::kMaxObstacles};
  OutputPort obstacles_, count_;
};

BlockType obstacle_reader_type() {
  std::vector<ParamSpec> params = endpoint_params("obstacles", "sensor_data", "tracked obstacles (ObstacleArray)");
  params.push_back(param::integer("capacity", 4, "number of slots of the output (messages with more are rejected)")
                       .in(Interval::closed(1, msg::kMaxObstacles)));
  params.push_back(param::real("margin", 0.5, "m", "r_safe = radius + margin (the message's radius has no margin)")
                       .in(Interval::at_least(0)));
  params.push_back(deadline_param(0.5, "largest age of a valid list before it is stale"));
  params.push_back(param::choice("on_stale", "hold", {"hold", "clear"},
                                 "while stale: hold the last list, or clear it (every slot absent)"));
  params.push_back(max_delay_param());
  params.push_back(param::real("max_abs_xy", 1.0e4, "m", "|x|, |y| beyond this are out of range").in(Interval::above(0)));
  params.push_back(param::real("max_speed", 20.0, "m/s", "|vx|, |vy| beyond this are out of range").in(Interval::above(0)));
  params.push_back(param::real("max_radius", 50.0, "m", "radius beyond this (or negative) is out of range")
                       .in(Interval::above(0)));
  return {"dds.obstacle_reader",
          "Obstacles over DDS (ObstacleArray on rt/obstacles) as world.obstacles' [x, y, vx, vy, r_safe] slots.",
          "Each hit takes the newest list without blocking. The first `capacity` slots take the message's obstacles "
          "in order, r_safe = radius + margin; the others are absent. A message is rejected whole (counted, the "
          "last list held) if it has more obstacles than the capacity (malformed), any non-finite field, a "
          "position, speed or radius out of range, or (max_delay > 0) an old stamp. age = monotonic time since the "
          "last valid list; stale = age > deadline; on_stale chooses hold or clear. Wire stale into "
          "dds.cmd_vel_writer's stop input to stop on stale obstacles.",
          std::move(params), factory_of<ObstacleReaderBlock>()};
}

TRELLIS_REGISTER_BLOCK(obstacle_reader_type());

}  // namespace
}  // namespace trellis::dds::blocks
