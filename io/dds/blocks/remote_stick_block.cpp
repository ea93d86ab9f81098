// dds.remote_stick: the operator's force-feedback side stick at the other end of the link, standing in for the
// simulated hmi.stick named `stick` (input target, output stick). It reads sensor_msgs/Joy (rt/joy: axes ->
// [u_joy, r_joy], buttons) and publishes the target the stick should follow (trellis_msgs/ForceFeedbackTarget on
// rt/trellis/force_feedback) from its `target` input, the controller's mapped automatic input (u_m, r_m).
// Joystick link fail-safe: while no valid Joy is younger than the deadline (0.25 s), the stick reads as its
// target (released: the blend gives u = u_a) or, by choice, a stop is requested.
// A flood cannot break the link (docs/deploy.md, "The stick link"): every sample of a tick is judged, the newest
// valid one is kept, samples from any writer but the bound operator, oversized and out-of-time ones are refused and
// counted, and the reader's history is deep enough that a burst does not push the operator's samples out.

#include <algorithm>
#include <cmath>
#include <cstring>

#include "io/dds/blocks/endpoints.h"
#include "io/dds/blocks/stick_link.h"
#include "runtime/registry.h"

namespace trellis::dds::blocks {
namespace {

// History depth of the Joy reader when the `depth` parameter is 0: a burst of this many foreign or invalid samples
// within one tick (10 ms) is needed before it can push the operator's newest sample out of the history.
constexpr std::int32_t kFloodDepth = 64;
// take_each batches per tick: one drains the history, the second takes what arrived meanwhile.
constexpr int kBatchesPerTick = 2;
constexpr double kLogInterval = 1.0;  // s between the rate-limited rejection lines on stderr

QosProfile stick_qos(const Params& p) {
  QosProfile q = qos_of(p);
  if (p.integer("depth") == 0) q.with_depth(kFloodDepth);
  return q;
}

failsafe::LinkLossAction action_of(const std::string& s) {
  return s == "stop" ? failsafe::LinkLossAction::stop : failsafe::LinkLossAction::release;
}

class RemoteStickBlock final : public Block {
 public:
  RemoteStickBlock(const Params& p, Declarations& d)
      : settings_(resolve_domain(p)),
        topic_(topic_of(p)),
        qos_(stick_qos(p)),
        on_loss_(action_of(p.text("on_loss"))),
        before_first_(action_of(p.text("before_first"))),
        max_delay_(p.real("max_delay")),
        max_future_(p.real("max_future")),
        max_axes_(static_cast<std::size_t>(p.integer("max_axes"))),
        max_buttons_(static_cast<std::size_t>(p.integer("max_buttons"))),
        rebind_after_(p.real("rebind_after")),
        operator_frame_id_(p.text("operator_frame_id")),
        n_buttons_(static_cast<int>(p.integer("buttons"))),
        feedback_topic_(p.text("feedback_topic")),
        feedback_qos_(qos_of(p, "feedback_qos", "depth")),
        stiffness_pitch_(p.real("stiffness_pitch")),
        stiffness_roll_(p.real("stiffness_roll")),
        prefix_(metric_prefix(topic_)),
        log_label_("dds.remote_stick on " + ros_topic_to_dds(topic_)) {
    axes_.axis_u = static_cast<int>(p.integer("axis_u"));
    axes_.axis_r = static_cast<int>(p.integer("axis_r"));
    axes_.sign_u = p.real("sign_u");
    axes_.sign_r = p.real("sign_r");
    axes_.tolerance = p.real("axis_tolerance");
    if (axes_.axis_u == axes_.axis_r) throw ParamError("axis_r", "axis_u and axis_r must be different axes");
    for (const char* s : {"sign_u", "sign_r"})
      if (std::abs(p.real(s)) != 1.0) throw ParamError(s, "a sign is +1 or -1");
    if (!feedback_topic_.empty()) (void)topic_of(p, "feedback_topic");
    if (static_cast<std::size_t>(std::max(axes_.axis_u, axes_.axis_r)) >= max_axes_)
      throw ParamError("max_axes", "must be greater than axis_u and axis_r");
    if (operator_frame_id_.size() > 255) throw ParamError("operator_frame_id", "longer than a frame_id (255)");
    held_.deadline_s = p.real("deadline");
    buttons_value_.assign(static_cast<std::size_t>(n_buttons_), 0.0);
    target_ = d.input("target", 2, "force-feedback target [u_m, r_m] (normalised): published for the operator station, "
                                   "and what the stick reads as while released");
    stick_ = d.output("stick", 2, "what the controller reads [u_joy, r_joy] in [-1, 1]: the operator's stick, or the "
                                  "target while the link is lost");
    raw_ = d.output("raw", 2, "the last valid stick position received [u_joy, r_joy] (0 before the first)");
    buttons_ = d.output("buttons", n_buttons_, "the last valid buttons (0 where the message has fewer)");
    valid_ = d.output("valid", 1, "1 while the link is up: a valid Joy younger than the deadline is held");
    stale_ = d.output("stale", 1, "1 - valid");
    age_ = d.output("age", 1, "age of the held Joy (s, monotonic clock), +inf before the first");
    d.may_be_infinite(age_);
    released_ = d.output("released", 1, "1 while the fail-safe substitutes the target for the stick");
    stop_ = d.output("stop", 1, "1 while the fail-safe requests a stop (on_loss/before_first: stop); wire it into "
                                "dds.cmd_vel_writer's stop input");
    rejected_ = d.output("rejected", 1, "Joy messages rejected so far (from another writer, oversized, non-finite, "
                                        "out of range, too few axes, late or stamped in the future)");
  }

  void initialize() override {
    joy_reader_.open(settings_, topic_, qos_);
    if (!feedback_topic_.empty()) ff_writer_.open(settings_, feedback_topic_, feedback_qos_);
    out(stick_).setZero();
    out(raw_).setZero();
    out(buttons_).setZero();
    out(valid_)[0] = 0.0;
    out(stale_)[0] = 1.0;
    out(age_)[0] = failsafe::kInf;
    out(released_)[0] = 1.0;
    out(stop_)[0] = before_first_ == failsafe::LinkLossAction::stop ? 1.0 : 0.0;
    out(rejected_)[0] = 0.0;
  }

  void output(const Tick& tick) override {
    take_every_joy();
    const double now = monotonic_s();
    const double age = held_.age(now);
    const bool link = failsafe::is_fresh(age, held_.deadline_s);
    const auto target = in<2>(target_);
    const failsafe::StickDecision dec = failsafe::stick_failsafe(
        link, u_joy_, r_joy_, target[0], target[1], held_.has ? on_loss_ : before_first_);
    out<2>(stick_) = Eigen::Vector2d(dec.u_joy, dec.r_joy);
    out<2>(raw_) = Eigen::Vector2d(u_joy_, r_joy_);
    auto b = out(buttons_);
    for (int i = 0; i < n_buttons_; ++i) b[i] = buttons_value_[static_cast<std::size_t>(i)];
    out(valid_)[0] = link ? 1.0 : 0.0;
    out(stale_)[0] = link ? 0.0 : 1.0;
    out(age_)[0] = age;
    out(released_)[0] = dec.released ? 1.0 : 0.0;
    out(stop_)[0] = dec.stop ? 1.0 : 0.0;
    out(rejected_)[0] = static_cast<double>(rejected_total());
    log_.maybe_write(log_label_.c_str(), rejected_total(), link_rejects_.foreign, now);
    const double dt = held_.started && tick.t > held_.last_t ? tick.t - held_.last_t : 0.0;
    if (held_.has) {
      released_log_.record(dec.released, tick.t, dt);
      stop_log_.record(dec.stop, tick.t, dt);
    }
    held_.tick(!link, tick.t);
    publish_feedback(target[0], target[1]);
  }

  void report(MetricsReport& m) const override {
    held_.report(m, prefix_, joy_reader_.errors());
    m.set(prefix_ + "link_lost_events", static_cast<std::int64_t>(held_.stale_log.events));
    m.set(prefix_ + "released_s", released_log_.active_time_s);
    m.set(prefix_ + "stop_requested_s", stop_log_.active_time_s);
    m.set(prefix_ + "feedback_written", static_cast<std::int64_t>(ff_writer_.stats().written));
    m.set(prefix_ + "rejected", static_cast<std::int64_t>(rejected_total()));  // all reasons, as the output
    m.set(prefix_ + "rejected_foreign", static_cast<std::int64_t>(link_rejects_.foreign));
    m.set(prefix_ + "rejected_oversize", static_cast<std::int64_t>(link_rejects_.oversize));
    m.set(prefix_ + "rejected_future", static_cast<std::int64_t>(link_rejects_.future));
    m.set(prefix_ + "operator_binds", static_cast<std::int64_t>(binding_.binds));
    m.set(prefix_ + "backlog_ticks", static_cast<std::int64_t>(backlog_ticks_));
    m.set(prefix_ + "rejection_log_lines", static_cast<std::int64_t>(log_.lines()));
  }

 private:
  std::uint64_t rejected_total() const noexcept { return held_.rejected.total() + link_rejects_.total(); }

  // Judges every Joy that arrived since the last tick and keeps the newest valid one of the bound operator.
  void take_every_joy() noexcept {
    const double now_mono = monotonic_s();
    // Asking DDS for the matched writers only once the operator has been silent long enough to matter.
    const bool silent = binding_.bound && rebind_after_ > 0.0 && now_mono - binding_.last_valid_s >= rebind_after_;
    if (silent && may_rebind(binding_, joy_reader_.writer_matched(binding_.writer), now_mono, rebind_after_))
      binding_.bound = false;  // the operator's writer is gone: the next valid sample binds its writer (S4)
    const double now_ros = 1e-9 * static_cast<double>(ros_now_ns());
    TakeAllInfo info;
    (void)joy_reader_.poll_each(
        [&](const msg::Joy& j, const dds_sample_info_t& si) noexcept { judge(j, si.publication_handle, now_ros, now_mono); },
        kBatchesPerTick, info);
    if (!info.drained && info.taken > 0) ++backlog_ticks_;
  }

  // One sample: refused (and counted) or taken as the newest valid stick of this tick.
  void judge(const msg::Joy& j, std::uint64_t writer, double now_ros, double now_mono) noexcept {
    if (!from_operator(binding_, writer) || !frame_id_matches(j.header)) {
      ++link_rejects_.foreign;
      return;
    }
    const auto axes = seq_view(j.axes);
    const auto buttons = seq_view(j.buttons);
    if (!joy_fits(axes.size(), buttons.size(), max_axes_, max_buttons_)) {
      ++link_rejects_.oversize;
      return;
    }
    double u = 0.0, r = 0.0;
    const failsafe::Verdict v = failsafe::check_stick(axes, axes_, u, r);
    if (v != failsafe::Verdict::accepted) {
      held_.rejected.add(v);
      return;
    }
    switch (check_stamp_window(stamp_seconds(j.header), now_ros, max_delay_, max_future_)) {
      case StampVerdict::in_time: break;
      case StampVerdict::late: held_.rejected.add(failsafe::Verdict::late); return;
      case StampVerdict::non_finite: held_.rejected.add(failsafe::Verdict::non_finite); return;
      case StampVerdict::future: ++link_rejects_.future; return;
    }
    if (!binding_.bound) {  // first contact (S3): this writer is the operator from now on
      binding_.bound = true;
      binding_.writer = writer;
      ++binding_.binds;
    }
    binding_.last_valid_s = now_mono;
    (void)held_.arrive(failsafe::Verdict::accepted, now_mono);
    u_joy_ = u;
    r_joy_ = r;
    for (int i = 0; i < n_buttons_; ++i)
      buttons_value_[static_cast<std::size_t>(i)] =
          static_cast<std::size_t>(i) < buttons.size() ? static_cast<double>(buttons[static_cast<std::size_t>(i)]) : 0.0;
  }

  bool frame_id_matches(const msg::Header& h) const noexcept {
    return operator_frame_id_.empty() ||
           std::strncmp(h.frame_id, operator_frame_id_.c_str(), sizeof h.frame_id) == 0;
  }

  void publish_feedback(double pitch, double roll) {
    if (!ff_writer_.is_open()) return;
    msg::ForceFeedbackTarget f{};
    stamp_header(f.header, "");
    const bool ok = std::isfinite(pitch) && std::isfinite(roll);
    f.pitch = ok ? std::clamp(pitch, -1.0, 1.0) : 0.0;
    f.roll = ok ? std::clamp(roll, -1.0, 1.0) : 0.0;
    f.pitch_stiffness = stiffness_pitch_;
    f.roll_stiffness = stiffness_roll_;
    f.enabled = ok;
    (void)ff_writer_.write(f);
  }

  DomainSettings settings_;
  std::string topic_;
  QosProfile qos_;
  failsafe::LinkLossAction on_loss_, before_first_;
  double max_delay_, max_future_;
  std::size_t max_axes_, max_buttons_;
  double rebind_after_;
  std::string operator_frame_id_;
  int n_buttons_;
  std::string feedback_topic_;
  QosProfile feedback_qos_;
  double stiffness_pitch_, stiffness_roll_;
  std::string prefix_, log_label_;
  failsafe::StickAxes axes_;
  HeldSample held_;
  OperatorBinding binding_;
  LinkRejectCounts link_rejects_;
  RejectionLog log_{kLogInterval};
  std::uint64_t backlog_ticks_ = 0;
  failsafe::ConditionLog released_log_, stop_log_;
  double u_joy_ = 0.0, r_joy_ = 0.0;
  std::vector<double> buttons_value_;
  BlockReader<msg::Joy> joy_reader_;
  BlockWriter<msg::ForceFeedbackTarget> ff_writer_;
  InputPort target_;
  OutputPort stick_, raw_, buttons_, valid_, stale_, age_, released_, stop_, rejected_;
};

BlockType remote_stick_type() {
  std::vector<ParamSpec> params = endpoint_params("joy", "sensor_data", "the operator's stick (sensor_msgs/Joy)");
  for (ParamSpec& spec : params)
    if (spec.name == "depth")
      spec.doc = "history depth of the Joy reader (0: 64, so that a burst within one tick cannot push the operator's "
                 "newest sample out; the force-feedback writer keeps its profile's)";
  params.push_back(deadline_param(0.25, "largest age of a valid Joy while the link counts as up (paper: < 0.25 s)"));
  params.push_back(param::choice("on_loss", "release", {"release", "stop"},
                                 "link lost: release = the stick reads as its target, so u = u_a (continue "
                                 "automatically); stop = request a zero command"));
  params.push_back(param::choice("before_first", "stop", {"release", "stop"},
                                 "before the first valid Joy: stop (wait for the operator station) or release"));
  // ROS joy + teleop_twist_joy: axes[1] is the left stick forward (+1 pushed forward), axes[0] the left stick
  // sideways (+1 pushed left, a positive yaw rate). docs/deploy.md, "Joystick axes", has the pads' layouts.
  params.push_back(param::integer("axis_u", 1, "index of the pitch (surge) axis in Joy.axes (ROS teleop_twist_joy: "
                                               "1, the left stick forward/back)")
                       .in(Interval::closed(0, 63)));
  params.push_back(param::integer("axis_r", 0, "index of the roll (yaw rate) axis in Joy.axes (ROS teleop_twist_joy: "
                                               "0, the left stick left/right)")
                       .in(Interval::closed(0, 63)));
  params.push_back(param::real("sign_u", 1.0, "", "+1 or -1: u_joy = sign_u * axes[axis_u]"));
  params.push_back(param::real("sign_r", 1.0, "", "+1 or -1: r_joy = sign_r * axes[axis_r]"));
  params.push_back(param::real("axis_tolerance", 0.05, "", "read axes beyond 1 + this are out of range (then clamped "
                                                           "to [-1, 1])")
                       .in(Interval::closed(0, 1)));
  params.push_back(param::integer("buttons", 1, "width of the buttons output").in(Interval::closed(1, 64)));
  params.push_back(param::integer("max_axes", 32, "a Joy with more axes is refused (oversize); a gamepad has 6-8")
                       .in(Interval::closed(1, 1024)));
  params.push_back(param::integer("max_buttons", 32, "a Joy with more buttons is refused (oversize); a gamepad has "
                                                     "11-17")
                       .in(Interval::closed(1, 1024)));
  params.push_back(param::real("max_delay", 0.5, "s",
                               "refuse a Joy stamped more than this before the robot's clock (ROS time; needs clocks "
                               "synchronised across machines); 0: off")
                       .in(Interval::at_least(0)));
  params.push_back(param::real("max_future", 0.1, "s",
                               "refuse a Joy stamped more than this after the robot's clock (the clocks' largest "
                               "offset); 0: off")
                       .in(Interval::at_least(0)));
  params.push_back(param::real("rebind_after", 1.0, "s",
                               "the operator is the writer of the first valid Joy; once DDS no longer matches that "
                               "writer and it has been silent this long, the next valid Joy's writer is bound. 0: "
                               "never re-bind (restart the robot to change the station)")
                       .in(Interval::at_least(0)));
  params.push_back(param::text("operator_frame_id", "",
                               "if set, only a Joy with this header.frame_id is the operator's (a guard against a "
                               "second station by mistake, not authentication: that is DDS Security); empty: any"));
  params.push_back(param::text("feedback_topic", "trellis/force_feedback",
                               "where the target is published (ForceFeedbackTarget); empty: not published"));
  params.push_back(param::choice("feedback_qos", "default", {"default", "sensor_data", "reliable", "best_effort"},
                                 "QoS of the force-feedback writer"));
  params.push_back(param::real("stiffness_pitch", 1000.0, "", "pitch_stiffness sent (Table IV: 1000)")
                       .in(Interval::at_least(0)));
  params.push_back(param::real("stiffness_roll", 1000.0, "", "roll_stiffness sent (Table IV: 1000)")
                       .in(Interval::at_least(0)));
  return {"dds.remote_stick",
          "The operator's force-feedback stick over DDS: Joy in (with the link-loss fail-safe), target out.",
          "Ports as hmi.stick (input target, output stick) so that it replaces it by name. Each hit takes every Joy "
          "that arrived (history depth 64 unless `depth` says otherwise) without blocking and keeps the newest valid "
          "one. Refused (counted, the last valid held): a Joy from a writer other than the bound operator (the "
          "writer of the first valid Joy; re-bound after rebind_after once DDS no longer matches it) or without "
          "operator_frame_id; with more than max_axes axes or max_buttons buttons; with any non-finite axis; with "
          "fewer axes than axis_u/axis_r need; with a read axis beyond 1 + axis_tolerance; stamped more than "
          "max_delay before or max_future after the robot's ROS time. link = a valid Joy younger than `deadline` "
          "(monotonic clock) is held. With the link, stick = [sign_u axes[axis_u], sign_r axes[axis_r]] (defaults: "
          "ROS teleop_twist_joy, axes[1] forward, axes[0] yaw); without it, stick = target (released: V_h = 0 and "
          "the blend gives u = u_a) and, with on_loss (before_first, until the first Joy) = stop, stop = 1. "
          "Publishes ForceFeedbackTarget {pitch = target[0], roll = target[1] clamped to [-1, 1], stiffnesses, "
          "enabled = finite target} every hit. At most one stderr line a second sums new rejections. Metrics "
          "dds.<topic>.*: link_lost_events, stale_s, released_s, rejected (all reasons), rejected_foreign, "
          "rejected_oversize, rejected_future, rejected_non_finite, ..., operator_binds, backlog_ticks.",
          std::move(params), factory_of<RemoteStickBlock>()};
}

TRELLIS_REGISTER_BLOCK(remote_stick_type());

}  // namespace
}  // namespace trellis::dds::blocks
