# ROS 2 message package of spgd's telemetry (issue 13): build it in a ROS 2 workspace
# (colcon build --packages-select spg_msgs). Not part of spg's own build; its wire form is
# proto/dds/ros2.idl, which spgd publishes with telemetry.ros2: true (docs/ros2.md).
cmake_minimum_required(VERSION 3.8)
project(spg_msgs)

find_package(ament_cmake REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(rosidl_default_generators REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/GripperState.msg"
  "msg/GripperState2.msg"
  "msg/ProfileStep.msg"
  "msg/CurvePoint.msg"
  "msg/StiffnessProfile.msg"
  "msg/OperationEvent.msg"
  DEPENDENCIES builtin_interfaces)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
