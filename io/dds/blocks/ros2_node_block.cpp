// dds.ros2_node: announces this process's DDS endpoints to ROS 2 as one node (name, namespace) on
// ros_discovery_info (rmw_dds_common/ParticipantEntitiesInfo, io/dds/ros2/discovery_info.h), so that
// `ros2 node list`, `ros2 node info` and rqt_graph show the robot. No inputs, no outputs of its own but the count
// of announced endpoints.

#include "io/dds/blocks/endpoints.h"
#include "io/dds/ros2/discovery_info.h"
#include "runtime/registry.h"

namespace trellis::dds::blocks {
namespace {

std::string checked(const Params& p, const char* name, std::string (*invalid)(std::string_view)) {
  const std::string& v = p.text(name);
  const std::string why = invalid(v);
  if (!why.empty()) throw ParamError(name, "'" + v + "' " + why);
  return v;
}

class Ros2NodeBlock final : public Block {
 public:
  Ros2NodeBlock(const Params& p, Declarations& d)
      : settings_(resolve_domain(p)),
        node_{checked(p, "node_name", ros2::invalid_node_name), checked(p, "namespace", ros2::invalid_node_namespace)} {
    readers_ = d.output("readers", 1, "ROS readers announced (0 before the first tick)");
    writers_ = d.output("writers", 1, "ROS writers announced (0 before the first tick)");
  }

  void initialize() override {
    participant_ = shared_participant(settings_);
    writer_.emplace(*participant_);
    out(readers_)[0] = out(writers_)[0] = 0.0;
  }

  void output(const Tick&) override {
    if (announced_) return;
    // Every block created its endpoints in initialize(), so at the first tick they are all there to list. Once:
    // the endpoints never change while the graph runs, and the writer keeps the sample for late joiners.
    announced_ = true;
    try {
      const ros2::RosEndpoints e = ros2::ros_endpoints_of(participant_->handle());
      if (!writer_->publish(node_, e)) ++failures_;
      out(readers_)[0] = static_cast<double>(e.readers.size());
      out(writers_)[0] = static_cast<double>(e.writers.size());
    } catch (const std::exception&) {
      ++failures_;
    }
  }

  // The node leaves the graph, as rmw_cyclonedds announces when a node is destroyed.
  void terminate() override {
    if (writer_ && announced_ && !writer_->publish_no_nodes()) ++failures_;
  }

  void report(MetricsReport& m) const override {
    m.set("dds.ros_discovery_info.announced", announced_ ? std::int64_t{1} : std::int64_t{0});
    m.set("dds.ros_discovery_info.failures", static_cast<std::int64_t>(failures_));
  }

 private:
  DomainSettings settings_;
  ros2::NodeIdentity node_;
  std::shared_ptr<const Participant> participant_;
  std::optional<ros2::DiscoveryInfoWriter> writer_;
  bool announced_ = false;
  std::uint64_t failures_ = 0;
  OutputPort readers_, writers_;
};

BlockType ros2_node_type() {
  std::vector<ParamSpec> params;
  for (ParamSpec& s : endpoint_params("unused", "default", ""))
    if (s.name == "domain_id" || s.name == "transport" || s.name == "discovery_tag") params.push_back(std::move(s));
  params.push_back(param::text("node_name", "trellis", "the ROS 2 node name shown by `ros2 node list`"));
  params.push_back(param::text("namespace", "/", "the node's namespace (\"/\" or \"/a200_0000\")"));
  return {"dds.ros2_node",
          "Announces this process to ROS 2 as a node (ros_discovery_info), listing the DDS blocks' ROS endpoints.",
          "At its first tick, lists the readers and writers of the process's participant on ROS topics (DDS "
          "names rt/...) and publishes one rmw_dds_common/msg/ParticipantEntitiesInfo on ros_discovery_info "
          "(reliable, transient local, keep last 1, as rmw_cyclonedds): the participant's GID and one node "
          "(namespace, node_name) with the GIDs of those readers and writers, each the entity's 16-byte DDS GUID "
          "as rmw_cyclonedds fills it. ROS 2 Iron, Jazzy, Kilted and Rolling (rmw_dds_common >= 2.0, 16-byte "
          "Gid) decode it; Humble (24-byte Gid) does not. At terminate() it publishes the participant with no "
          "nodes. Use the same domain settings as the other DDS blocks (they share the participant). "
          "metrics.json: dds.ros_discovery_info.announced, failures.",
          std::move(params), factory_of<Ros2NodeBlock>()};
}

TRELLIS_REGISTER_BLOCK(ros2_node_type());

}  // namespace
}  // namespace trellis::dds::blocks
