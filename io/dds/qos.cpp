#include "io/dds/qos.h"

#include <stdexcept>
#include <string>

namespace trellis::dds {

QosProfile QosProfile::ros_default() {
  QosProfile p;
  p.reliability = Reliability::Reliable;
  p.durability = Durability::Volatile;
  p.history = History::KeepLast;
  p.depth = 10;
  return p;
}

QosProfile QosProfile::sensor_data() {
  QosProfile p;
  p.reliability = Reliability::BestEffort;
  p.durability = Durability::Volatile;
  p.history = History::KeepLast;
  p.depth = 5;
  return p;
}

QosProfile QosProfile::from_name(std::string_view name) {
  if (name == "default" || name == "ros_default" || name == "reliable") return ros_default();
  if (name == "sensor_data" || name == "best_effort") return sensor_data();
  throw std::invalid_argument("unknown QoS profile '" + std::string(name) +
                              "' (expected default, ros_default, reliable, sensor_data or best_effort)");
}

QosPtr make_qos(const QosProfile& p, Endpoint endpoint) {
  if (p.history == History::KeepLast && p.depth < 1)
    throw std::invalid_argument("QoS: keep-last depth must be at least 1, got " + std::to_string(p.depth));
  if (p.max_blocking_time.count() < 0) throw std::invalid_argument("QoS: max_blocking_time must not be negative");
  QosPtr q(dds_create_qos());
  if (!q) throw std::bad_alloc();
  dds_qset_reliability(
      q.get(), p.reliability == Reliability::Reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
      static_cast<dds_duration_t>(p.max_blocking_time.count()));
  dds_qset_durability(
      q.get(), p.durability == Durability::Volatile ? DDS_DURABILITY_VOLATILE : DDS_DURABILITY_TRANSIENT_LOCAL);
  if (p.history == History::KeepLast)
    dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, p.depth);
  else
    dds_qset_history(q.get(), DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
  // Plain CDR (XCDR1) as ROS 2 uses; Cyclone would pick it for these final types anyway, this makes it explicit.
  const dds_data_representation_id_t reps[2] = {DDS_DATA_REPRESENTATION_XCDR1, DDS_DATA_REPRESENTATION_XCDR2};
  dds_qset_data_representation(q.get(), endpoint == Endpoint::Writer ? 1 : 2, reps);
  return q;
}

}  // namespace trellis::dds
