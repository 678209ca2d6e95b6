# SPDX-License-Identifier: MIT
# rkg_robot: the robot action nodes (Servo, Approach, Grasp, Release, Retreat) over a simulated
# workcell that advances between behaviour-tree ticks, and scenario files run as tasks.
# Links the executor and the control stack; the executor itself never links this.
find_package(nlohmann_json REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
add_library(rkg_robot
  robot_session.cpp
  robot_actions.cpp
  scenario_task.cpp
)
target_link_libraries(rkg_robot
  PUBLIC rkg_executor rkg_control
  PRIVATE nlohmann_json::nlohmann_json opencv_imgcodecs)
