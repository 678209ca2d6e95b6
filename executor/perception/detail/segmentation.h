// SPDX-License-Identifier: MIT
// Colour segmentation, shape features and gripper detection on OpenCV images (internal).
#pragma once

#include <optional>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "executor/perception/perception.h"

namespace rkg::executor::perception::detail {

/// Binary mask (CV_8U, 255 inside) of the pixels of `hsv` inside the colour window, its hue
/// range narrowed to [hue - below, hue + above] (see hueWindows).
cv::Mat colorMask(const cv::Mat& hsv, const ColorModel& model, int below, int above);

/// Hue reach of each model below and above its nominal hue: its tolerance, cut where another
/// model's window overlaps it at the hue halfway between the two, so that a pixel whose hue
/// lies between two objects' belongs to the nearer one (a basket's brown rim is not a lemon).
std::vector<std::pair<int, int>> hueWindows(const std::vector<ColorModel>& models);

/// Shape features of one segmented blob, in full-image pixels.
struct BlobFeatures {
  double area = 0;
  Point2 centroid, endA, endB;
  Point2 longA, longB, shortA, shortB;
  cv::Rect bbox;
  std::vector<cv::Point> contour;  ///< full-image coordinates
};

/// One connected component of a mask.
struct Component {
  cv::Moments moments;
  std::vector<cv::Point> contour;  ///< full-image coordinates
  Point2 centroid() const { return {moments.m10 / moments.m00, moments.m01 / moments.m00}; }
};

/// Connected components of `mask` (offset by `origin`) of at least `minArea` pixels.
std::vector<Component> findComponents(const cv::Mat& mask, cv::Point origin, double minArea);

/// Features of the union of components (an object split by an occluder is still one object):
/// raw moments add up, outlines are pooled.
BlobFeatures describe(const std::vector<const Component*>& parts);

/// The background pockets that the union of `parts` encloses only together with `occluder`
/// (full-image mask): the inside of a ring-shaped outline (a can's rim around its top) that a
/// finger cuts open. Their moments (full-image pixels; no contour) keep a cut object's
/// centroid where the whole outline puts it; nothing when the occluder does not touch the parts
/// or nothing is enclosed.
std::optional<Component> enclosedWith(const std::vector<const Component*>& parts,
                                      const cv::Mat& occluder);

/// Centre of an ellipse fitted to the outline points that are not next to `occluders`
/// (full-image mask) nor on the image border; nothing when too little outline is visible or
/// the fitted centre lies outside the image.
std::optional<Point2> unoccludedCenter(const std::vector<cv::Point>& contour,
                                       const cv::Mat& occluders, cv::Size image);

/// The gripper's fingertips in the lower part of the frame: dark, unsaturated pixels (HSV
/// saturation at most kGripperSatMax and value at most kGripperValMax).
inline constexpr int kGripperSatMax = 90, kGripperValMax = 78;
struct GripperFeatures {
  Point2 left, right;
  cv::Mat mask;  ///< full-image mask of the gripper
};
/// The gripper's pixels of a BGR image: exactly cv::inRange of its HSV conversion within
/// (0, 0, 0)-(179, kGripperSatMax, kGripperValMax), without converting it.
void darkMask(const cv::Mat& bgr, cv::Mat& mask);
/// `bgr` (the colour frame) is read only from row `top` down (gripperTop(rows) by default; a
/// row above the previous frame's tips when they are known, as the fingers move little in the
/// image). `mask` is the caller's buffer, reused from frame to frame; the result's mask shares
/// it.
std::optional<GripperFeatures> findGripper(const cv::Mat& bgr, int top, cv::Mat& mask);
/// The first image row where the fingers are looked for.
inline int gripperTop(int rows) { return rows * 11 / 20; }

/// Swaps the pair when that matches the previous pair better (stable line orientation).
void keepOrder(Point2& a, Point2& b, const Point2& prevA, const Point2& prevB);

}  // namespace rkg::executor::perception::detail
