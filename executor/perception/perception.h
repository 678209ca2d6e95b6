// SPDX-License-Identifier: MIT
// Colour/shape perception of named objects and of the gripper in camera frames, with
// frame-to-frame tracking; produces the points and lines that geometric constraints use.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "drivers/camera.h"
#include "executor/perception/features.h"

namespace rkg::executor::perception {

/// An HSV window (OpenCV ranges: hue 0-179, saturation and value 0-255). Hue wraps around.
struct ColorModel {
  int hue = 0;
  int hueTolerance = 10;
  int satMin = 90, satMax = 255;
  int valMin = 50, valMax = 255;

  /// A window around the hue of a nominal RGB colour, for objects whose appearance is known.
  static ColorModel fromRgb(int r, int g, int b, int hueTolerance = 9);
};

/// What perception knows about one object: its name and its appearance.
struct ObjectModel {
  std::string name;
  ColorModel color;
  double minArea = 60;  ///< px: smaller blobs are noise
};

enum class TrackState { Unseen, Tracked, Predicted, Lost };
const char* trackStateName(TrackState s);

struct PerceptionOptions {
  int maxMissedFrames = 6;  ///< frames a target may go unsegmented (KLT-predicted) before Lost
  double maxJump = 90;      ///< px a target may move between frames before it is a mismatch
  bool useKlt = true;
  /// px an outline-fitted centre may differ from its KLT-predicted position before the
  /// prediction is used instead, for up to `maxCenterHold` consecutive frames.
  double maxCenterJump = 12;
  int maxCenterHold = 12;
};

/// Per-frame perception. `update` never throws on image content: a target that cannot be found
/// becomes `Predicted` and then `Lost`, which the controller turns into a Failure.
class Perception {
 public:
  Perception(std::vector<ObjectModel> objects, const PerceptionOptions& options = {});
  ~Perception();
  Perception(Perception&&) noexcept;
  Perception& operator=(Perception&&) noexcept;

  /// Processes a frame (frames with an already-seen sequence number are skipped).
  void update(const drivers::Frame& frame);
  /// Forgets every track (for a new task).
  void reset();

  TrackState state(const std::string& object) const;
  /// The named point feature, when the object is tracked or predicted and has that feature.
  std::optional<Point2> point(const FeatureRef& ref) const;
  std::optional<Line2> line(const FeatureRef& ref) const;
  /// Segmented area of an object in pixels (0 when not seen in the last frame).
  double area(const std::string& object) const;
  /// True when the object was segmented in the last frame, touches the image border and is
  /// under a third of the largest area it has had: most of it is out of view, so its features
  /// are unreliable (a search should bring it into view first).
  bool mostlyOutOfView(const std::string& object) const;
  /// Depth (m) over the object's pixels in the last frame with depth, when known: the given
  /// quantile (0.5 the median, 0.1 the nearest tenth, e.g. a container's rim).
  std::optional<double> depth(const std::string& object, double quantile = 0.5) const;
  /// The mean camera-frame point (x, y, z in m) of the object's pixels up to 4 mm behind its
  /// nearest `fraction` by depth: for an object seen from above, the middle of its top surface.
  std::optional<std::array<double, 3>> nearestSurfacePoint(const std::string& object,
                                                           const drivers::Intrinsics& k,
                                                           double fraction = 0.2) const;
  /// Median depth of the surface just around the object (e.g. the table it stands on).
  std::optional<double> surroundDepth(const std::string& object) const;
  /// The given quantile of the depths just around the object: a high one (0.8) is the floor
  /// the object rests on even when nearer walls (a drawer's, a box's) surround it.
  std::optional<double> surroundDepth(const std::string& object, double quantile) const;
  /// Models, for adding objects at run time.
  void addObject(const ObjectModel& model);
  bool knows(const std::string& object) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rkg::executor::perception
