# A ROS 2 package (ament), not part of the trellis build: copy or link this folder into a ROS 2 workspace's src/.
cmake_minimum_required(VERSION 3.8)
project(trellis_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/Obstacle.msg"
  "msg/ObstacleArray.msg"
  "msg/SharedControlTelemetry.msg"
  "msg/ForceFeedbackTarget.msg"
  DEPENDENCIES std_msgs)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
