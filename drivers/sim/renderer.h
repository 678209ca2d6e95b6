// SPDX-License-Identifier: MIT
// Renders the scene through a pinhole camera with OpenCV: shaded, textured polygons drawn far
// to near, a depth image, and sensor noise.
#pragma once

#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "drivers/camera.h"
#include "drivers/sim/scene.h"

namespace rkg::drivers::sim {

struct RenderOptions {
  double noiseSigma = 3.0;  ///< grey levels of Gaussian pixel noise
  unsigned seed = 1;
  bool depth = true;
};

class Renderer {
 public:
  Renderer(const Intrinsics& intrinsics, const RenderOptions& options = {});

  /// A mesh that is not part of the scene (the gripper) and its world pose.
  using Extra = std::pair<const Mesh*, Eigen::Isometry3d>;

  /// Draws `scene` and `extras` seen from `worldFromCamera` (camera z forward, x right,
  /// y down) into `frame.color` (BGR) and `frame.depth` (metres along z, CV_32F).
  void render(const Scene& scene, const std::vector<Extra>& extras,
              const Eigen::Isometry3d& worldFromCamera, long sequence, Frame& frame);

  const Intrinsics& intrinsics() const { return k_; }

 private:
  struct Face {
    float depth;
    int first, count;  ///< into points_
    cv::Scalar color;
    float nx, ny, nz, d;  ///< the face's plane in camera coordinates: n . X = d
  };
  void collect(const Mesh& mesh, const Eigen::Isometry3d& worldFromObject,
               const Eigen::Isometry3d& cameraFromWorld);
  void buildTable(const Scene& scene);

  Intrinsics k_;
  RenderOptions options_;
  Mesh table_;
  const Scene* tableFor_ = nullptr;
  cv::Mat noisePos_, noiseNeg_;
  cv::Mat faceIds_;  ///< per pixel, 1 + the index of the face drawn last (0: none)
  std::vector<Face> faces_;
  std::vector<cv::Point> points_;
  Eigen::Vector3d light_;
};

}  // namespace rkg::drivers::sim
