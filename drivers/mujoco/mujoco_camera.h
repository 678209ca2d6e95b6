// SPDX-License-Identifier: MIT
// The eye-in-hand colour + depth camera on MuJoCo: a RealSense-D405-like pinhole rendered
// offscreen through EGL (no display), with shadows, pixel and depth noise, depth holes where a
// stereo camera loses depth, frame latency and dropped frames.
#pragma once

#include <deque>
#include <memory>
#include <mutex>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "drivers/camera.h"
#include "drivers/clock.h"

namespace rkg::drivers::mujoco {

struct CameraOptions {
  Intrinsics intrinsics{640, 480, 393.0, 393.0, 313.0, 241.0};  ///< fx must equal fy
  double fps = 30;
  /// Camera pose in the tool (TCP) frame, OpenCV convention (z forward, y down): as the
  /// kinematic simulator's, 8 cm off the gripper axis and 16 cm behind the pads.
  Eigen::Isometry3d mount = defaultMount();
  double latency = 0.0;        ///< s from capture to delivery
  double dropRate = 0.0;       ///< probability that a frame is lost (the previous one stays)
  double colorNoise = 2.0;     ///< std dev of Gaussian pixel noise, 0..255 units
  double depthNoise = 0.002;   ///< m of depth noise (std dev) at 1 m; it grows with depth^2
  double minDepth = 0.07;      ///< m: nearer than this there is no depth (0)
  double maxDepth = 1.5;       ///< m: farther than this there is no depth (0)
  double edgeHoleStep = 0.01;  ///< m: a depth jump this large leaves an occlusion hole
  int edgeHoleWidth = 3;       ///< pixels of hole left of a nearer surface's edge
  double speckleRate = 0.001;  ///< fraction of pixels starting a small random hole
  bool shadows = true;
  int shadowSize = 1024;  ///< shadow map resolution (texels a side)
  unsigned seed = 1;      ///< noise and drops; the world sets it from its seed

  static Eigen::Isometry3d defaultMount();
  /// Vertical field of view and the size of the rendered image, of which the frame is a
  /// crop that puts the principal point at (cx, cy).
  double renderFovyDeg() const;
  int renderWidth() const;
  int renderHeight() const;
};

class MujocoWorld;

/// Any thread may grab; grabs are served one at a time (one GL context), and a grab renders
/// from a copy of the state, so it never holds the physics up.
class MujocoCamera final : public Camera {
 public:
  /// Throws DriverError(Communication) when no offscreen OpenGL context can be made, or
  /// DriverError(InvalidCommand) for intrinsics it cannot render (fx != fy).
  MujocoCamera(MujocoWorld& world, SimClock& clock, const CameraOptions& options);
  ~MujocoCamera() override;
  MujocoCamera(const MujocoCamera&) = delete;
  MujocoCamera& operator=(const MujocoCamera&) = delete;

  Intrinsics intrinsics() const override { return options_.intrinsics; }
  /// The frame captured one camera period slot `latency` ago (the last one delivered when
  /// that one was dropped); rendered on first request, then the same until the next slot.
  Frame grab() override;
  /// Renders the current state now: no latency, no drop, with noise.
  Frame renderNow();
  /// Camera pose in the world, OpenCV convention (z forward, y down).
  Eigen::Isometry3d worldFromCamera() const;
  const CameraOptions& options() const { return options_; }
  /// Renders without noise or holes (tests, calibration).
  void setIdeal(bool ideal);

  /// Called by the world after each physics step, holding its physics mutex: keeps the state at
  /// each frame slot.
  void record();

 private:
  struct Snapshot {
    long slot = 0;
    std::vector<double> qpos;
  };
  struct Gl;
  /// Needs `renderMutex_`.
  Frame render(const std::vector<double>& qpos, long slot);
  void addNoise(Frame& f);
  bool dropped(long slot) const;

  MujocoWorld& world_;
  SimClock& clock_;
  CameraOptions options_;
  std::unique_ptr<Gl> gl_;
  std::mutex snapshotMutex_;  ///< guards `snapshots_` (held for a copy)
  std::deque<Snapshot> snapshots_;
  std::mutex renderMutex_;  ///< guards the GL side and everything below
  Frame last_;
  long lastSlot_ = -1;
  long sequence_ = 0;
  bool ideal_ = false;
  std::mt19937 rng_;
  cv::Mat colorNoise_, depthNoise_;  ///< noise banks, read at a random offset per frame
};

}  // namespace rkg::drivers::mujoco
