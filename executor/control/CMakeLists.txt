# SPDX-License-Identifier: MIT
# rkg_control: UIBVS constraints, Broyden Jacobian, controller, action primitives, scenarios.
# Depends on rkg_drivers (robot, camera, simulator for scenarios), rkg_perception and Eigen.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.2 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
add_library(rkg_control
  constraints.cpp
  broyden_jacobian.cpp
  uibvs_controller.cpp
  actions.cpp
  scenario.cpp
)
target_link_libraries(rkg_control
  PUBLIC rkg_driver_factory rkg_perception Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json opencv_imgcodecs)
target_compile_definitions(rkg_control PRIVATE RKG_DEFAULT_SCENES_DIR="${RKG_SCENES_DIR}")
set(RKG_SCENARIOS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/scenarios" CACHE INTERNAL "Control scenario files")
