// dds.imu_reader: a ROS 2 IMU driver's sensor_msgs/Imu (rt/imu/data), standing in for drivers.imu_heading in front
// of estimation.pose_assembly: the heading in the orchard frame from the orientation quaternion (ENU, REP 145),
// its stamp in graph time and a valid flag. Every sample is judged (finite fields, covariance shapes, an
// orientation present, a unit quaternion, frame, stamp); rejected ones are counted and the last valid one held.

#include <cmath>
#include <numbers>

#include "io/drivers/geodesy.h"
#include "io/dds/blocks/sensor_reader.h"
#include "runtime/registry.h"

namespace trellis::dds::blocks {
namespace {

using ros2::Verdict;
constexpr double kDeg = std::numbers::pi / 180.0;

class ImuReaderBlock final : public ros2::SensorReaderBlock<msg::Imu> {
 public:
  ImuReaderBlock(const Params& p, Declarations& d)
      : SensorReaderBlock(p, d, "orientation",
                          "messages rejected so far (non-finite, no orientation, bad quaternion, bad covariance, "
                          "wrong frame, late)"),
        frame_id_(p.text("frame_id")),
        theta_rows_(drivers::geodesy::LocalFrame({}, p.real("row_bearing")).theta()),
        declination_(p.real("declination") * kDeg),
        mounting_yaw_(p.real("mounting_yaw")),
        quaternion_tolerance_(p.real("quaternion_tolerance")) {
    heading_ = d.output("heading", 1,
                        "robot heading in the orchard frame (rad, wrapped to (-pi, pi]) of the held sample; 0 before "
                        "the first");
    yaw_enu_ = d.output("yaw_enu", 1, "the IMU's yaw as received, counter-clockwise from east (rad, wrapped)");
    yaw_rate_ = d.output("yaw_rate", 1, "angular_velocity.z of the held sample (rad/s, about the IMU's z axis)");
  }

 private:
  struct Held {
    double heading = 0.0, yaw_enu = 0.0, yaw_rate = 0.0;
  };

  void examine(const msg::Imu& m) override {
    Verdict v = check_header(m.header, frame_id_, /*require_nonzero_stamp=*/false);
    if (v == Verdict::accepted) v = ros2::check_imu(m, quaternion_tolerance_);
    if (!offer(v)) return;
    const auto& q = m.orientation;
    const double n = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
    Held h;
    h.yaw_enu = failsafe::yaw_of_quaternion(q.x / n, q.y / n, q.z / n, q.w / n);
    h.heading = ros2::orchard_heading(h.yaw_enu, declination_, theta_rows_, mounting_yaw_);
    h.yaw_rate = m.angular_velocity.z;
    candidate_ = h;
  }
  void hold_candidate() override { held_value_ = candidate_; }
  void write_values() override {
    out(heading_)[0] = held_value_.heading;
    out(yaw_enu_)[0] = held_value_.yaw_enu;
    out(yaw_rate_)[0] = held_value_.yaw_rate;
  }

  std::string frame_id_;
  double theta_rows_, declination_, mounting_yaw_, quaternion_tolerance_;
  Held candidate_, held_value_;
  OutputPort heading_, yaw_enu_, yaw_rate_;
};

BlockType imu_reader_type() {
  std::vector<ParamSpec> params =
      ros2::sensor_reader_params("imu/data", "sensor_data", "the IMU driver's fused orientation (sensor_msgs/Imu)",
                                 0.05, "largest age of a valid sample before it is stale (10 periods at 200 Hz)");
  params.push_back(param::real("row_bearing", 90.0, "deg",
                               "bearing of the rows (+X), degrees clockwise from true north (as the GNSS reader)"));
  params.push_back(param::real("declination", 0.0, "deg",
                               "magnetic declination (east positive) when the IMU's yaw is magnetic; 0 when true"));
  params.push_back(param::real("mounting_yaw", 0.0, "rad", "IMU x axis relative to the robot's x axis (ccw)"));
  params.push_back(param::real("quaternion_tolerance", 0.1, "", "largest | |q| - 1 | accepted")
                       .in(Interval::closed(0, 1)));
  params.push_back(param::text("frame_id", "", "expected header.frame_id (e.g. imu_link); empty: any"));
  return {"dds.imu_reader",
          "A ROS 2 IMU's orientation (sensor_msgs/Imu on rt/imu/data) as the heading in the orchard frame, for "
          "estimation.pose_assembly.",
          "Takes every sample of the tick without blocking and holds the newest valid one. A sample is rejected "
          "(counted by kind as dds.<topic>.rejected_*) when any of orientation, angular_velocity, "
          "linear_acceleration or the three covariances is not finite (non_finite); orientation_covariance[0] is "
          "-1 (ROS: no orientation estimate) or the quaternion is zero (malformed); | |q| - 1 | exceeds "
          "quaternion_tolerance (out_of_range); a covariance not marked -1 has a negative variance, is not "
          "symmetric or not positive semi-definite by its 2 x 2 minors (malformed); header.frame_id differs from "
          "frame_id; nanosec >= 1e9; or (max_delay > 0) the stamp is older than max_delay against ROS time. "
          "yaw_enu = atan2(2(wz + xy), 1 - 2(y^2 + z^2)) of the normalised quaternion (ENU, REP 145); heading = "
          "wrap(yaw_enu - declination - theta_rows - mounting_yaw), theta_rows = 90 deg - row_bearing, as "
          "drivers.imu_heading. Wire heading, stamp and valid to estimation.pose_assembly's heading, imu_stamp, "
          "imu_valid (and set its heading_offset to 0 when mounting_yaw is set here).",
          std::move(params), factory_of<ImuReaderBlock>()};
}

TRELLIS_REGISTER_BLOCK(imu_reader_type());

}  // namespace
}  // namespace trellis::dds::blocks
