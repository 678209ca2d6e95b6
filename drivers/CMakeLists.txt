# SPDX-License-Identifier: MIT
# rkg_drivers: RobotDriver/Camera interfaces, the virtual clock and the Kinova Gen3 simulator.
# Knows nothing of RDF; the real Kortex driver joins only with RKG_WITH_KORTEX.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
find_package(nlohmann_json 3.2 REQUIRED)

add_library(rkg_drivers
  clock.cpp
  types.cpp
  sim/gen3_kinematics.cpp
  sim/mesh.cpp
  sim/scene.cpp
  sim/gripper.cpp
  sim/renderer.cpp
  sim/sim_arm.cpp
  sim/sim_camera.cpp
  sim/sim_world.cpp
  sim/sim_workcell.cpp
  safety/safety_driver.cpp
)
# Eigen and OpenCV appear in public headers (camera.h's cv::Mat, the simulator's poses).
target_link_libraries(rkg_drivers
  PUBLIC Eigen3::Eigen ${OpenCV_LIBS}
  PRIVATE nlohmann_json::nlohmann_json)
target_include_directories(rkg_drivers SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

# Scene files shipped with the simulator; tests and tools find them here.
set(RKG_SCENES_DIR "${CMAKE_CURRENT_SOURCE_DIR}/scenes" CACHE INTERNAL "Simulator scene files")

if(RKG_WITH_KORTEX)
  add_subdirectory(kortex)
endif()

# The MuJoCo simulator (physics, headless EGL rendering) joins when MuJoCo and EGL are found.
# Headers and library are looked up directly: Debian 12's mujocoConfig.cmake names a qhull
# include directory that only libqhull-dev provides.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(MUJOCO_LIBRARY mujoco)
find_package(OpenGL QUIET COMPONENTS EGL)
if(MUJOCO_INCLUDE_DIR AND MUJOCO_LIBRARY AND OpenGL_EGL_FOUND)
  set(rkg_mujoco_default ON)
else()
  set(rkg_mujoco_default OFF)
endif()
option(RKG_WITH_MUJOCO "Build the MuJoCo simulator driver (libmujoco-dev, EGL)" ${rkg_mujoco_default})
if(RKG_WITH_MUJOCO)
  add_subdirectory(mujoco)
endif()

# The factory names every driver, so it sits above them: rkg_drivers, and MuJoCo / Kortex when
# they are built (generator expressions: their targets may be defined after this file).
add_library(rkg_driver_factory factory.cpp)
target_link_libraries(rkg_driver_factory
  PUBLIC rkg_drivers
  PRIVATE nlohmann_json::nlohmann_json
          $<TARGET_NAME_IF_EXISTS:rkg_drivers_mujoco> $<TARGET_NAME_IF_EXISTS:rkg_kortex>)
target_compile_definitions(rkg_driver_factory PRIVATE
  $<$<TARGET_EXISTS:rkg_drivers_mujoco>:RKG_WITH_MUJOCO_DRIVER>
  $<$<TARGET_EXISTS:rkg_kortex>:RKG_WITH_KORTEX>)
