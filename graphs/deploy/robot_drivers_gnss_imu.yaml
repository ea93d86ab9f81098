# The robot with its own localisation hardware instead of a ROS 2 localisation node publishing rt/pose: the RTK
# GNSS receiver (ArduSimple simpleRTK2B, NMEA over USB) and the IMU (Xsens MTi-630, MT binary over USB) read by
# trellis's drivers, combined by the experiment's pose assembly (estimation.pose_assembly, the paper's "simple
# custom ROS node", Sec. IV-F) into the pose the controller reads. Built on robot_drivers_estop.yaml, so the
# operator station's e-stop is a stop reason as well.
#   gnss  drivers.nmea_gnss      GGA -> WGS-84 -> ECEF -> ENU at the datum -> orchard frame (X along the rows)
#   imu   drivers.imu_heading    MTData2 quaternion -> yaw -> heading in the orchard frame
#   pose  estimation.pose_assembly  antenna - R(psi) lever_arm, stale when either source is older than its deadline
# `pose` is removed and defined again (its ports differ from dds.pose_reader's), so robot.yaml's wires from it are
# made again here: to the controller, to the monitors (rows, tracking, clearance), stop bit 0 and the telemetry;
# keep them in step with robot.yaml. Wiring, permissions and the datum: docs/deploy.md, "Hardware drivers".
#
# PLACEHOLDERS, to be measured on site before the robot moves: the datum (the orchard frame's origin, the robot's
# start of Fig. 7, as WGS-84 latitude, longitude and ellipsoidal height; the values below are near the LIDO site
# but not surveyed), the rows' bearing (clockwise from true north), the antenna's lever arm on the robot, and the
# IMU's mounting yaw and the local magnetic declination.
#   trellis deploy graphs/deploy/robot_drivers_gnss_imu.yaml -o out/robot
name: robot_drivers_gnss_imu
description: robot.yaml with the GNSS receiver and the IMU read by trellis's drivers (no localisation node).
base: robot_drivers_estop.yaml
remove: [pose]
blocks:
  gnss:
    type: drivers.nmea_gnss
    params:
      device: /dev/ttyACM0           # the simpleRTK2B's USB port (udev: /dev/serial/by-id/usb-u-blox_...)
      baud: 115200
      datum: [46.3821, 11.2883, 262.0]   # PLACEHOLDER [lat deg, lon deg, ellipsoidal height m]
      row_bearing: 0.0                   # PLACEHOLDER: bearing of the rows (+X), degrees clockwise from north
      min_quality: rtk_float             # RTK fixed or float; single and DGPS fixes are metres off: not between rows
      deadline: 0.25
  imu:
    type: drivers.imu_heading
    sample_time: 0.01                # read at the controller's 100 Hz (the newest of the 200 Hz samples)
    params:
      device: /dev/ttyUSB0           # the MTi-630's USB cable (udev: /dev/serial/by-id/usb-Xsens_...)
      baud: 115200
      protocol: xsens_mt
      row_bearing: 0.0               # the same as gnss.row_bearing
      declination: 0.0               # PLACEHOLDER: magnetic declination (deg, east positive) if the MTi's yaw is magnetic
      mounting_yaw: 0.0              # IMU x axis relative to the robot's x axis (rad)
      deadline: 0.05
  pose:
    type: estimation.pose_assembly
    params:
      lever_arm: [0.0, 0.0]          # PLACEHOLDER (exp8's value): antenna [ahead, left] of the reference point (m)
      heading_offset: 0.0            # the mounting yaw is applied by imu
      gnss_deadline: 0.25
      imu_deadline: 0.05
      initial_pose: [0, 0, 0]
  sensors_rejected:                  # the drivers' rejection counters, in the telemetry's first slot
    type: math.sum
    params: {signs: "++"}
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
  signals: [pose.pose, pose.stale, pose.gnss_age, pose.imu_age, gnss.position, gnss.height, gnss.quality, gnss.valid,
            gnss.age, gnss.link, gnss.satellites, gnss.hdop, gnss.rejected, imu.heading, imu.valid, imu.age, imu.link,
            imu.rejected]
