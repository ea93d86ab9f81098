<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>trellis_msgs</name>
  <version>0.1.0</version>
  <description>
    ROS 2 definitions of trellis's own DDS messages (obstacles, shared-control telemetry, force-feedback target),
    field for field the same as io/dds/idl/trellis_msgs.idl, so that ros2 topic echo and rosbag2 can decode what
    a trellis controller publishes. Build it in a ROS 2 workspace; trellis itself does not need it.
  </description>
  <maintainer email="maintainers@users.noreply.example">trellis maintainers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <depend>std_msgs</depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
