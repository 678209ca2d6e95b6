# SPDX-License-Identifier: MIT
# Driver tests: kinematics against Kinova's figures, the simulator's arm, gripper, scene, camera.
add_executable(rkg_drivers_tests
  clock_test.cpp
  concurrency_test.cpp
  gen3_kinematics_test.cpp
  scene_test.cpp
  sim_arm_test.cpp
  sim_camera_test.cpp
  safety_driver_test.cpp
)
target_link_libraries(rkg_drivers_tests PRIVATE rkg_driver_factory GTest::gtest_main)
target_compile_definitions(rkg_drivers_tests PRIVATE RKG_SCENES_DIR="${RKG_SCENES_DIR}")
gtest_discover_tests(rkg_drivers_tests DISCOVERY_TIMEOUT 60)

# Each public header compiles on its own (drivers, perception, control).
set(rkg_control_stack_headers
  drivers/types.h drivers/clock.h drivers/robot_driver.h drivers/camera.h
  drivers/safety/safety_driver.h drivers/workcell.h drivers/factory.h drivers/sim/sim_workcell.h
  drivers/sim/gen3_kinematics.h drivers/sim/mesh.h drivers/sim/scene.h drivers/sim/gripper.h
  drivers/sim/renderer.h drivers/sim/sim_arm.h drivers/sim/sim_camera.h drivers/sim/sim_world.h
  executor/perception/features.h executor/perception/perception.h
  executor/control/constraints.h executor/control/broyden_jacobian.h
  executor/control/uibvs_controller.h executor/control/actions.h executor/control/scenario.h)
set(header_sources "")
foreach(h ${rkg_control_stack_headers})
  string(MAKE_C_IDENTIFIER ${h} id)
  set(src ${CMAKE_CURRENT_BINARY_DIR}/header_check/${id}.cpp)
  file(CONFIGURE OUTPUT ${src} CONTENT "#include \"${h}\"\n")
  list(APPEND header_sources ${src})
endforeach()
add_library(rkg_control_stack_header_check OBJECT ${header_sources})
target_link_libraries(rkg_control_stack_header_check PRIVATE rkg_drivers)
if(TARGET rkg_control)
  target_link_libraries(rkg_control_stack_header_check PRIVATE rkg_control)
endif()
add_dependencies(rkg_drivers_tests rkg_control_stack_header_check)

# The MuJoCo driver's tests, when it is built.
if(TARGET rkg_drivers_mujoco)
  add_subdirectory(mujoco)
endif()
