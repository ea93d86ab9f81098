// dds.clock_reader: simulated time from ROS 2's /clock (rosgraph_msgs/Clock on rt/clock, what `ros2 bag play
// --clock` and simulators publish). While it runs, the process's ROS time is the clock's (io/dds/ros2/sim_clock.h):
// the DDS readers judge header stamps (max_delay) against the bag's time instead of the wall clock, and the
// writers stamp headers with it, as ROS 2 nodes do with use_sim_time. Its own outputs give the time and its age.

#include <cstdint>

#include "io/dds/blocks/endpoints.h"
#include "io/dds/blocks/sensor_reader.h"
#include "io/dds/ros2/sensor_checks.h"
#include "io/dds/ros2/sim_clock.h"
#include "runtime/registry.h"

namespace trellis::dds::blocks {
namespace {

class ClockReaderBlock final : public HeldSampleReaderBlock {
 public:
  ClockReaderBlock(const Params& p, Declarations& d)
      : settings_(resolve_domain(p)), topic_(topic_of(p)), qos_(qos_of(p)), prefix_(metric_prefix(topic_)) {
    held_.deadline_s = p.real("deadline");
    time_ = d.output("time", 1, "the newest valid clock (s since its epoch); 0 before the first");
    declare_status_outputs(d, "clock", "clock samples rejected so far (nanosec >= 1e9)");
  }
  ~ClockReaderBlock() override { release(); }

  void initialize() override {
    reader_.open(settings_, topic_, qos_);
    if (!acquired_) {
      ros2::acquire_sim_time();
      acquired_ = true;
    }
    write_outputs(failsafe::kInf);
  }

  void output(const Tick& tick) override {
    const double now = monotonic_s();
    TakeAllInfo taken;
    const bool ok = reader_.poll_each(
        [&](const msg::Clock& c, const dds_sample_info_t&) {
          if (!held_.arrive(ros2::check_stamp(c.clock, false), now)) return;
          const std::int64_t ns = from_ros_time(c.clock);
          if (ns < latest_ns_) ++backwards_;  // a bag played again, or a simulator reset: ROS time jumps back
          latest_ns_ = ns;
          ros2::set_sim_time_ns(ns);
        },
        ros2::kTakeBatches, taken);
    if (reader_.is_open() && !ok) ++transport_errors_;
    const double age = held_.age(monotonic_s());
    write_outputs(age);
    held_.tick(!held_.fresh(now), tick.t);
  }

  void terminate() override { release(); }

  void report(MetricsReport& m) const override {
    held_.report(m, prefix_, transport_errors_);
    m.set(prefix_ + "backward_jumps", static_cast<std::int64_t>(backwards_));
  }

 private:
  void release() noexcept {
    if (acquired_) ros2::release_sim_time();
    acquired_ = false;
  }
  void write_outputs(double age) {
    write_status_outputs(age);
    out(time_)[0] = 1e-9 * static_cast<double>(latest_ns_);
  }

  DomainSettings settings_;
  std::string topic_;
  QosProfile qos_;
  std::string prefix_;
  BlockReader<msg::Clock> reader_;
  bool acquired_ = false;
  std::int64_t latest_ns_ = 0;
  std::uint64_t backwards_ = 0;
  std::uint64_t transport_errors_ = 0;
  OutputPort time_;
};

BlockType clock_reader_type() {
  std::vector<ParamSpec> params =
      endpoint_params("clock", "sensor_data", "simulated time (rosgraph_msgs/Clock; ROS 2 publishes it best effort)");
  params.push_back(deadline_param(1.0, "largest age of the newest clock sample before it is stale"));
  return {"dds.clock_reader",
          "Simulated ROS time from /clock (rosgraph_msgs/Clock on rt/clock): the DDS blocks judge and stamp with "
          "it while this block runs.",
          "Takes every clock sample of the tick without blocking; a sample with nanosec >= 1e9 is rejected "
          "(malformed). From initialize() to terminate(), ROS time in this process is the newest valid clock: "
          "the reference of every reader's max_delay check and of the header stamps the writers send, as "
          "use_sim_time makes it in ROS 2. Before the first clock sample, stamps read 0 and the readers of "
          "io/dds/ros2 (the sensor readers) judge every stamped sample late when max_delay > 0 (fail safe). The "
          "clock a reader judges against is at most one tick and one /clock period old (rosbag2 publishes the "
          "clock at 40 Hz by default: `--clock 100` for 100 Hz): keep max_delay above both. A clock that jumps "
          "back (the bag played again) is taken and counted as dds.<topic>.backward_jumps. time is the clock in "
          "seconds; age is its age on the monotonic clock.",
          std::move(params), factory_of<ClockReaderBlock>()};
}

TRELLIS_REGISTER_BLOCK(clock_reader_type());

}  // namespace
}  // namespace trellis::dds::blocks
