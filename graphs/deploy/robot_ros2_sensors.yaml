# The robot fed by ROS 2 drivers instead of trellis's serial drivers: a ROS 2 GNSS driver's sensor_msgs/NavSatFix
# (e.g. ublox_dgnss or nmea_navsat_driver on /fix) and a ROS 2 IMU driver's sensor_msgs/Imu (e.g. xsens_mti_driver
# on /imu/data), read by dds.navsatfix_reader and dds.imu_reader and combined by the same pose assembly as
# robot_drivers_gnss_imu.yaml (estimation.pose_assembly, the paper's "simple custom ROS node", Sec. IV-F). The
# robot also announces itself as the ROS 2 node /trellis/shared_control (dds.ros2_node), so `ros2 node list` and
# rqt_graph show it next to the drivers. Built on robot_drivers_estop.yaml like the serial-driver variant.
#   gnss  dds.navsatfix_reader  NavSatFix -> WGS-84 -> ECEF -> ENU at the datum -> orchard frame (X along the rows)
#   imu   dds.imu_reader        Imu orientation (ENU, REP 145) -> yaw -> heading in the orchard frame
#   pose  estimation.pose_assembly  antenna - R(psi) lever_arm, stale when either source is older than its deadline
# `pose` is removed and defined again (its ports differ from dds.pose_reader's), so robot.yaml's wires from it are
# made again here, as in robot_drivers_gnss_imu.yaml: keep the two in step with robot.yaml.
#
# ROS 2 side (docs/dds.md, "ROS 2 interoperability"): the same ROS_DOMAIN_ID, RMW_IMPLEMENTATION=rmw_cyclonedds_cpp,
# and a CYCLONEDDS_URI naming the robot's interface on both sides (transport: auto follows it). The drivers
# publish best effort (sensor data QoS), which these readers' sensor_data profile matches.
#
# PLACEHOLDERS, to be measured on site before the robot moves: the datum, the rows' bearing, the antenna's lever
# arm, the IMU's mounting yaw and the declination (as in robot_drivers_gnss_imu.yaml), and the drivers' frame ids.
#   trellis deploy graphs/deploy/robot_ros2_sensors.yaml -o out/robot
name: robot_ros2_sensors
description: robot.yaml with the pose assembled from ROS 2 NavSatFix and Imu topics; announced as a ROS 2 node.
base: robot_drivers_estop.yaml
remove: [pose]
blocks:
  gnss:
    type: dds.navsatfix_reader
    params:
      topic: fix
      datum: [46.3821, 11.2883, 262.0]   # PLACEHOLDER [lat deg, lon deg, ellipsoidal height m]
      row_bearing: 0.0                   # PLACEHOLDER: bearing of the rows (+X), degrees clockwise from north
      min_status: gbas_fix               # RTK drivers report RTK fixed and float as STATUS_GBAS_FIX
      max_horizontal_std: 0.1            # m: single and DGPS fixes are metres off, not between rows
      frame_id: gps_link                 # PLACEHOLDER: the driver's frame_id
      deadline: 0.25
  imu:
    type: dds.imu_reader
    params:
      topic: imu/data
      row_bearing: 0.0                   # the same as gnss.row_bearing
      declination: 0.0                   # PLACEHOLDER: if the driver's yaw is magnetic
      mounting_yaw: 0.0                  # IMU x axis relative to the robot's x axis (rad)
      frame_id: imu_link                 # PLACEHOLDER: the driver's frame_id
      deadline: 0.05
  pose:
    type: estimation.pose_assembly
    params:
      lever_arm: [0.0, 0.0]              # PLACEHOLDER: antenna [ahead, left] of the reference point (m)
      heading_offset: 0.0                # the mounting yaw is applied by imu
      gnss_deadline: 0.25
      imu_deadline: 0.05
      initial_pose: [0, 0, 0]
  sensors_rejected:                      # the readers' rejection counters, in the telemetry's first slot
    type: math.sum
    params: {signs: "++"}
  ros2_node:
    type: dds.ros2_node
    params: {node_name: shared_control, namespace: /trellis}
wires:
  - gnss.position -> pose.gnss_position
  - gnss.stamp -> pose.gnss_stamp
  - gnss.valid -> pose.gnss_valid
  - imu.heading -> pose.heading
  - imu.stamp -> pose.imu_stamp
  - imu.valid -> pose.imu_valid
  - pose.pose -> controller.pose, rows.pose
  - "pose.pose[0:2] -> tracking.position, clearance.position"
  - pose.stale -> stop.u1, telemetry.pose_stale
  - gnss.rejected -> sensors_rejected.u1
  - imu.rejected -> sensors_rejected.u2
  - sensors_rejected.y -> rejected.u1
log:
  signals: [pose.pose, pose.stale, pose.gnss_age, pose.imu_age, gnss.position, gnss.height, gnss.status,
            gnss.horizontal_std, gnss.valid, gnss.age, gnss.rejected, imu.heading, imu.valid, imu.age, imu.rejected]
