// SPDX-License-Identifier: MIT
// A camera as the executor sees it: timestamped colour (and optional depth) frames, intrinsics.
#pragma once

#include <opencv2/core/mat.hpp>

namespace rkg::drivers {

/// Pinhole intrinsics in pixels (no distortion: the D405 streams are rectified).
struct Intrinsics {
  int width = 640;
  int height = 480;
  double fx = 393, fy = 393, cx = 313, cy = 241;
};

/// One frame: BGR 8-bit colour, and depth in metres (CV_32F, 0 where unknown) when the camera
/// has it. `sequence` increases by one per new frame.
struct Frame {
  cv::Mat color;
  cv::Mat depth;
  double timestamp = 0;  ///< seconds on the camera's clock
  long sequence = 0;
};

class Camera {
 public:
  virtual ~Camera() = default;
  virtual Intrinsics intrinsics() const = 0;
  /// The newest frame; the same frame (same `sequence`) until the camera has a new one.
  virtual Frame grab() = 0;
};

}  // namespace rkg::drivers
