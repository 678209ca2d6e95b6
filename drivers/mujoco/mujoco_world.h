// SPDX-License-Identifier: MIT
// One MuJoCo workcell: the virtual clock that steps the physics, the scene (its objects' poses
// read back from the physics), the Gen3 arm with its gripper, and the eye-in-hand camera.
#pragma once

#include <memory>
#include <mutex>
#include <string>

#include "drivers/mujoco/model.h"
#include "drivers/mujoco/mujoco_arm.h"
#include "drivers/mujoco/mujoco_camera.h"
#include "drivers/sim/scene.h"

struct mjModel_;
struct mjData_;

namespace rkg::drivers::mujoco {

struct WorldOptions {
  ArmOptions arm;
  CameraOptions camera;
  /// 0: objects where the scene puts them, colours and light as written; else object poses
  /// (the scene's jitter), colours, light and camera noise are drawn from it.
  unsigned seed = 0;
  double timestep = 0.002;     ///< s per physics step (the clock's step)
  double settleSeconds = 0.3;  ///< physics run at construction so objects come to rest
  bool cameraEnabled = true;   ///< false: no OpenGL context, `camera()` throws
  GripperModel gripper;
  ArmModel armModel;
};

/// Thread safety: one thread steps the clock (the executor's); any thread may read the arm's and
/// the camera's state and call their methods. The physics state (mjData) is guarded by
/// `physicsMutex()`, held for one physics step or one command at a time, never for a render or
/// a whole blocking move; state reads come from a snapshot published after every step.
class MujocoWorld {
 public:
  /// Builds the model of the scene document `sceneJson` (drivers/README.md's format), puts the
  /// arm at the scene's start and lets the objects settle. Throws sim::SceneError for a bad
  /// scene, DriverError when MuJoCo rejects the model or no GL context can be made.
  explicit MujocoWorld(const std::string& sceneJson, const WorldOptions& options = {});
  static std::unique_ptr<MujocoWorld> fromFile(const std::string& path,
                                               const WorldOptions& options = {});
  ~MujocoWorld();
  MujocoWorld(const MujocoWorld&) = delete;
  MujocoWorld& operator=(const MujocoWorld&) = delete;

  SimClock& clock() { return clock_; }
  /// The scene with every object's pose (and the drawer's travel) as the physics has it now.
  /// The reference is for the thread that steps the clock; other threads use `isInside` and
  /// `containerOf`.
  sim::Scene& scene();
  /// Whether `object` rests inside `container` now (from the physics' poses); any thread.
  bool isInside(const std::string& object, const std::string& container);
  /// The container `object` rests in now, or empty; any thread.
  std::string containerOf(const std::string& object);
  MujocoArm& arm() { return *arm_; }
  MujocoCamera& camera();
  bool hasCamera() const { return camera_ != nullptr; }

  /// An object's pose in the world now (any thread). Throws sim::SceneError for an unknown name.
  Eigen::Isometry3d objectPose(const std::string& name) const;
  /// The scene object a MuJoCo body belongs to, or empty.
  std::string objectOfBody(int body) const;
  const std::string& mjcf() const { return mjcf_; }
  mjModel_* model() const { return model_; }
  /// The live physics state: read or write it only while holding `physicsMutex()`.
  mjData_* data() const { return data_; }
  std::mutex& physicsMutex() const { return physics_; }
  double timestep() const { return clock_.stepSeconds(); }

 private:
  void step(double dt);
  Eigen::Isometry3d objectPoseLocked(const std::string& name) const;
  void updateSceneLocked();

  SimClock clock_;
  sim::Scene scene_;
  std::string mjcf_;
  mjModel_* model_ = nullptr;
  mjData_* data_ = nullptr;
  mutable std::mutex physics_;
  std::vector<int> objectBodies_;  ///< scene.objects[i]'s body id
  std::vector<int> slideQpos_;     ///< its slide joint's qpos address, or -1
  std::unique_ptr<MujocoArm> arm_;
  std::unique_ptr<MujocoCamera> camera_;
  int stepperId_ = -1;
};

}  // namespace rkg::drivers::mujoco
