// dds.navsatfix_reader: a ROS 2 GNSS driver's sensor_msgs/NavSatFix (rt/fix), standing in for drivers.nmea_gnss
// in front of estimation.pose_assembly: the antenna position in the orchard frame (WGS-84 -> ECEF -> ENU at the
// datum -> rows, io/drivers/geodesy.h), its stamp in graph time and a valid flag. Every sample is judged (status,
// service, fields, covariance, frame, stamp); rejected ones are counted and the last valid fix is held.

#include <cmath>

#include "io/drivers/geodesy.h"
#include "io/dds/blocks/sensor_reader.h"
#include "runtime/registry.h"

namespace trellis::dds::blocks {
namespace {

namespace geodesy = drivers::geodesy;
using ros2::Verdict;

std::int8_t min_status_of(const std::string& s) {
  if (s == "gbas_fix") return msg::navsat::kStatusGbasFix;
  if (s == "sbas_fix") return msg::navsat::kStatusSbasFix;
  return msg::navsat::kStatusFix;
}

geodesy::LocalFrame frame_of(const Params& p) {
  const std::vector<double>& d = p.vector("datum");
  if (std::abs(d[0]) > 90.0) throw ParamError("datum", "latitude (first element) must lie in [-90, 90] degrees");
  if (std::abs(d[1]) > 180.0)
    throw ParamError("datum", "longitude (second element) must lie in [-180, 180] degrees");
  return geodesy::LocalFrame({d[0], d[1], d[2]}, p.real("row_bearing"));
}

class NavSatFixReaderBlock final : public ros2::SensorReaderBlock<msg::NavSatFix> {
 public:
  NavSatFixReaderBlock(const Params& p, Declarations& d)
      : SensorReaderBlock(p, d, "fix",
                          "messages rejected so far (no fix, unknown service, non-finite, out of range, bad "
                          "covariance, wrong frame, zero stamp, late)"),
        frame_(frame_of(p)),
        frame_id_(p.text("frame_id")),
        max_distance_(p.real("max_distance")) {
    limits_.min_status = min_status_of(p.text("min_status"));
    limits_.require_service = p.boolean("require_service");
    limits_.max_horizontal_std = p.real("max_horizontal_std");
    const std::vector<double>& datum = p.vector("datum");
    if (datum[0] == 0.0 && datum[1] == 0.0)
      d.warn("dds.navsatfix_reader: the datum is (0, 0): set it to the orchard's origin (lat, lon, ellipsoidal "
             "height); fixes farther than max_distance from it are rejected");
    position_ = d.output("position", 2,
                         "antenna position [x, y] in the orchard frame (m) of the held fix; [0, 0] before the first");
    height_ = d.output("height", 1, "antenna height above the datum's tangent plane (m) of the held fix");
    status_ = d.output("status", 1, "NavSatStatus.status of the held fix (0 fix, 1 SBAS, 2 GBAS); -2 before the first");
    horizontal_std_ = d.output("horizontal_std", 1,
                               "sqrt(max(east, north variance)) of the held fix (m); NaN when its covariance is "
                               "unknown or before the first");
    d.may_be_nan(horizontal_std_);
  }

 private:
  struct Fix {
    Eigen::Vector3d local = Eigen::Vector3d::Zero();
    double status = msg::navsat::kStatusUnknown;
    double horizontal_std = std::nan("");
  };

  void examine(const msg::NavSatFix& m) override {
    Verdict v = check_header(m.header, frame_id_, /*require_nonzero_stamp=*/true);
    if (v == Verdict::accepted) v = ros2::check_navsat_fix(m, limits_);
    Fix f;
    if (v == Verdict::accepted) {
      f.local = frame_.local({m.latitude, m.longitude, m.altitude});
      if (std::hypot(f.local.x(), f.local.y()) > max_distance_) v = Verdict::out_of_range;
    }
    if (!offer(v)) return;
    f.status = m.status.status;
    if (m.position_covariance_type != msg::navsat::kCovarianceUnknown)
      f.horizontal_std = std::sqrt(std::max(m.position_covariance[0], m.position_covariance[4]));
    candidate_ = f;
  }
  void hold_candidate() override { held_fix_ = candidate_; }
  void write_values() override {
    out<2>(position_) = held_fix_.local.head<2>();
    out(height_)[0] = held_fix_.local.z();
    out(status_)[0] = held_fix_.status;
    out(horizontal_std_)[0] = held_fix_.horizontal_std;
  }

  geodesy::LocalFrame frame_;
  std::string frame_id_;
  double max_distance_;
  ros2::NavSatLimits limits_;
  Fix candidate_, held_fix_;
  OutputPort position_, height_, status_, horizontal_std_;
};

BlockType navsatfix_reader_type() {
  std::vector<ParamSpec> params = ros2::sensor_reader_params(
      "fix", "sensor_data", "the GNSS driver's fix (sensor_msgs/NavSatFix)", 0.25,
      "largest age of a valid fix before it is stale (2.5 periods at 10 Hz)");
  params.push_back(param::vector("datum", {0.0, 0.0, 0.0}, "deg, deg, m",
                                 "the orchard frame's origin: WGS-84 latitude, longitude, ellipsoidal height")
                       .size(3));
  params.push_back(param::real("row_bearing", 90.0, "deg",
                               "bearing of the rows (+X), degrees clockwise from true north (as drivers.nmea_gnss)"));
  params.push_back(param::choice("min_status", "fix", {"fix", "sbas_fix", "gbas_fix"},
                                 "least NavSatStatus accepted: fix (STATUS_FIX and better), sbas_fix, gbas_fix "
                                 "(RTK drivers report RTK as GBAS_FIX)"));
  params.push_back(param::boolean("require_service", true,
                                  "reject fixes whose service is SERVICE_UNKNOWN (0): a status of STATUS_FIX (0) "
                                  "with service 0 is what a zero-initialised message reads"));
  params.push_back(param::real("max_horizontal_std", 0.0, "m",
                               "reject fixes whose sqrt(max(east, north variance)) exceeds this, and fixes with an "
                               "unknown covariance; 0: no gate")
                       .in(Interval::at_least(0)));
  params.push_back(param::real("max_distance", 10000.0, "m", "fixes farther from the datum are rejected as out of range")
                       .in(Interval::above(0)));
  params.push_back(param::text("frame_id", "", "expected header.frame_id (e.g. gps_link); empty: any"));
  return {"dds.navsatfix_reader",
          "A ROS 2 GNSS fix (sensor_msgs/NavSatFix on rt/fix) as the antenna position in the orchard frame, for "
          "estimation.pose_assembly.",
          "Takes every sample of the tick without blocking and holds the newest valid one. A sample is rejected "
          "(counted by kind in metrics.json as dds.<topic>.rejected_*) when its status is outside "
          "[STATUS_UNKNOWN, STATUS_GBAS_FIX] or its covariance type outside [UNKNOWN, KNOWN] (malformed); its "
          "status is below min_status (STATUS_UNKNOWN -2 and STATUS_NO_FIX -1 always are) or, with "
          "require_service, its service is SERVICE_UNKNOWN (out_of_range); latitude, longitude or altitude is not "
          "finite, |lat| > 90, |lon| > 180, |alt| > 1e5 m, or the fix lies farther than max_distance from the "
          "datum (out_of_range); the covariance (unless its type is UNKNOWN) has a non-finite element, a negative "
          "variance, is not symmetric or not positive semi-definite by its 2 x 2 minors, or (DIAGONAL_KNOWN) has "
          "off-diagonal elements (malformed); the horizontal-std gate; header.frame_id differs from frame_id; the "
          "stamp is all zero (an unset header) or its nanosec >= 1e9; or (max_delay > 0) the stamp is older than "
          "max_delay against ROS time (the /clock time while dds.clock_reader runs). position is the fix in the "
          "orchard frame (exact WGS-84 geodesy, the same as drivers.nmea_gnss with the same datum and "
          "row_bearing). Wire position, stamp and valid to estimation.pose_assembly's gnss_position, gnss_stamp, "
          "gnss_valid.",
          std::move(params), factory_of<NavSatFixReaderBlock>()};
}

TRELLIS_REGISTER_BLOCK(navsatfix_reader_type());

}  // namespace
}  // namespace trellis::dds::blocks
