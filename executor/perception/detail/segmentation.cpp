// SPDX-License-Identifier: MIT
// Colour windows, blob moments and outlines, ellipse fits and the gripper's fingertips.
#include "executor/perception/detail/segmentation.h"

#include <algorithm>
#include <climits>
#include <cmath>

#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

namespace rkg::executor::perception::detail {

namespace {
double dist(const Point2& a, const Point2& b) { return std::hypot(a.u - b.u, a.v - b.v); }
}  // namespace

std::vector<std::pair<int, int>> hueWindows(const std::vector<ColorModel>& models) {
  std::vector<std::pair<int, int>> out;
  for (const ColorModel& a : models) {
    int below = a.hueTolerance, above = a.hueTolerance;
    for (const ColorModel& b : models) {
      if (&a == &b) continue;
      // Signed hue difference on the 180-step circle, in (-90, 90].
      int d = ((b.hue - a.hue) % 180 + 180) % 180;
      if (d > 90) d -= 180;
      if (d == 0 || std::abs(d) > a.hueTolerance + b.hueTolerance) continue;
      // A hue exactly halfway stays with both.
      if (d > 0)
        above = std::min(above, d / 2);
      else
        below = std::min(below, -d / 2);
    }
    out.emplace_back(below, above);
  }
  return out;
}

cv::Mat colorMask(const cv::Mat& hsv, const ColorModel& m, int below, int above) {
  cv::Mat mask;
  const int lo = m.hue - below, hi = m.hue + above;
  if (lo >= 0 && hi <= 179) {
    cv::inRange(hsv, cv::Scalar(lo, m.satMin, m.valMin), cv::Scalar(hi, m.satMax, m.valMax), mask);
  } else {
    // The window wraps around red: two ranges.
    cv::Mat a, b;
    const int l = (lo + 180) % 180, h = hi % 180;
    cv::inRange(hsv, cv::Scalar(l, m.satMin, m.valMin), cv::Scalar(179, m.satMax, m.valMax), a);
    cv::inRange(hsv, cv::Scalar(0, m.satMin, m.valMin), cv::Scalar(h, m.satMax, m.valMax), b);
    cv::bitwise_or(a, b, mask);
  }
  static const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, {3, 3});
  cv::morphologyEx(mask, mask, cv::MORPH_OPEN, kernel);
  return mask;
}

std::vector<Component> findComponents(const cv::Mat& mask, cv::Point origin, double minArea) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE, origin);
  std::vector<Component> out;
  for (auto& c : contours) {
    Component k;
    k.moments = cv::moments(c);
    if (k.moments.m00 < minArea) continue;
    k.contour = std::move(c);
    out.push_back(std::move(k));
  }
  return out;
}

BlobFeatures describe(const std::vector<const Component*>& parts) {
  BlobFeatures b;
  double m00 = 0, m10 = 0, m01 = 0, m20 = 0, m11 = 0, m02 = 0;
  for (const Component* p : parts) {
    m00 += p->moments.m00;
    m10 += p->moments.m10;
    m01 += p->moments.m01;
    m20 += p->moments.m20;
    m11 += p->moments.m11;
    m02 += p->moments.m02;
    b.contour.insert(b.contour.end(), p->contour.begin(), p->contour.end());
  }
  b.area = m00;
  b.centroid = {m10 / m00, m01 / m00};
  const double mu20 = m20 / m00 - b.centroid.u * b.centroid.u;
  const double mu02 = m02 / m00 - b.centroid.v * b.centroid.v;
  const double mu11 = m11 / m00 - b.centroid.u * b.centroid.v;
  // Principal axis from the second central moments; extremities by projecting the outline.
  const double theta = 0.5 * std::atan2(2 * mu11, mu20 - mu02);
  const double du = std::cos(theta), dv = std::sin(theta);
  double tmin = 1e9, tmax = -1e9;
  for (const cv::Point& p : b.contour) {
    const double t = (p.x - b.centroid.u) * du + (p.y - b.centroid.v) * dv;
    tmin = std::min(tmin, t);
    tmax = std::max(tmax, t);
  }
  b.endA = {b.centroid.u + tmin * du, b.centroid.v + tmin * dv};
  b.endB = {b.centroid.u + tmax * du, b.centroid.v + tmax * dv};
  const cv::RotatedRect r = cv::minAreaRect(b.contour);
  double ang = r.angle * CV_PI / 180.0;
  double len = r.size.width, wid = r.size.height;
  if (wid > len) {
    std::swap(len, wid);
    ang += CV_PI / 2;
  }
  const double lu = std::cos(ang), lv = std::sin(ang);
  b.longA = {r.center.x - lu * len / 2, r.center.y - lv * len / 2};
  b.longB = {r.center.x + lu * len / 2, r.center.y + lv * len / 2};
  b.shortA = {r.center.x + lv * wid / 2, r.center.y - lu * wid / 2};
  b.shortB = {r.center.x - lv * wid / 2, r.center.y + lu * wid / 2};
  b.bbox = cv::boundingRect(b.contour);
  return b;
}

std::optional<Component> enclosedWith(const std::vector<const Component*>& parts,
                                      const cv::Mat& occluder) {
  if (parts.empty() || occluder.empty()) return std::nullopt;
  cv::Rect box;
  std::vector<std::vector<cv::Point>> outlines;
  for (const Component* p : parts) {
    box |= cv::boundingRect(p->contour);
    outlines.push_back(p->contour);
  }
  box = cv::Rect(box.x - 2, box.y - 2, box.width + 4, box.height + 4) &
        cv::Rect(0, 0, occluder.cols, occluder.rows);
  if (box.area() == 0) return std::nullopt;
  const cv::Mat occ = occluder(box);
  if (cv::countNonZero(occ) == 0) return std::nullopt;
  cv::Mat object = cv::Mat::zeros(box.size(), CV_8U);
  cv::drawContours(object, outlines, -1, cv::Scalar(255), cv::FILLED, cv::LINE_8, cv::noArray(),
                   INT_MAX, -box.tl());
  // The object's colour fades where it meets the occluder (a few pixels of antialiasing and
  // noise): a wider occluder and a closing seal those gaps.
  static const cv::Mat seal = cv::getStructuringElement(cv::MORPH_ELLIPSE, {7, 7});
  cv::Mat joined;
  cv::dilate(occ, joined, seal);
  joined |= object;
  cv::morphologyEx(joined, joined, cv::MORPH_CLOSE, seal);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(joined, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  cv::Mat pockets = cv::Mat::zeros(box.size(), CV_8U);
  cv::drawContours(pockets, contours, -1, cv::Scalar(255), cv::FILLED);
  pockets.setTo(0, object);
  pockets.setTo(0, occ);
  const cv::Moments m = cv::moments(pockets, true);
  if (m.m00 < 1) return std::nullopt;
  // Local moments shifted to full-image coordinates.
  const double x = box.x, y = box.y;
  Component k;
  k.moments = m;
  k.moments.m10 = m.m10 + x * m.m00;
  k.moments.m01 = m.m01 + y * m.m00;
  k.moments.m20 = m.m20 + 2 * x * m.m10 + x * x * m.m00;
  k.moments.m02 = m.m02 + 2 * y * m.m01 + y * y * m.m00;
  k.moments.m11 = m.m11 + x * m.m01 + y * m.m10 + x * y * m.m00;
  return k;
}

std::optional<Point2> unoccludedCenter(const std::vector<cv::Point>& contour,
                                       const cv::Mat& occluders, cv::Size image) {
  std::vector<cv::Point2f> visible;
  visible.reserve(contour.size());
  for (const cv::Point& p : contour) {
    if (p.x <= 1 || p.y <= 1 || p.x >= image.width - 2 || p.y >= image.height - 2) continue;
    if (!occluders.empty() && occluders.at<std::uint8_t>(p.y, p.x)) continue;
    visible.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y));
  }
  if (visible.size() < 12 || visible.size() < contour.size() / 3) return std::nullopt;
  const cv::RotatedRect e = cv::fitEllipse(visible);
  if (!std::isfinite(e.center.x) || !std::isfinite(e.center.y)) return std::nullopt;
  const cv::Rect box = cv::boundingRect(contour);
  const double slack = std::max(box.width, box.height);
  if (e.center.x < box.x - slack || e.center.x > box.x + box.width + slack ||
      e.center.y < box.y - slack || e.center.y > box.y + box.height + slack)
    return std::nullopt;
  // A centre outside the image comes from a short arc: no use to a constraint in the image.
  if (e.center.x < 0 || e.center.y < 0 || e.center.x >= image.width || e.center.y >= image.height)
    return std::nullopt;
  return Point2{e.center.x, e.center.y};
}

void darkMask(const cv::Mat& bgr, cv::Mat& mask) {
  // OpenCV's 8-bit saturation is round(255 (max - min) / max) (through a fixed-point table);
  // for max <= kGripperValMax, "at most 90" is exactly 510 (max - min) <= 181 max (the unit
  // test compares every colour with cvtColor + inRange), 16 pixels at a time.
  static_assert(kGripperSatMax == 90 && kGripperValMax == 78, "the bound below is for these");
  mask.create(bgr.size(), CV_8U);
  for (int y = 0; y < bgr.rows; ++y) {
    const uchar* p = bgr.ptr<uchar>(y);
    uchar* m = mask.ptr<uchar>(y);
    int x = 0;
#if CV_SIMD128
    const cv::v_uint8x16 valMax = cv::v_setall_u8(kGripperValMax);
    const cv::v_uint16x8 k510 = cv::v_setall_u16(510), k181 = cv::v_setall_u16(181);
    for (; x + 16 <= bgr.cols; x += 16) {
      cv::v_uint8x16 b, g, r;
      cv::v_load_deinterleave(p + 3 * x, b, g, r);
      const cv::v_uint8x16 hi = cv::v_max(b, cv::v_max(g, r));
      const cv::v_uint8x16 lo = cv::v_min(b, cv::v_min(g, r));
      cv::v_uint16x8 h0, h1, d0, d1;
      cv::v_expand(hi, h0, h1);
      cv::v_expand(hi - lo, d0, d1);
      const cv::v_uint16x8 s0 = cv::v_mul_wrap(d0, k510) <= cv::v_mul_wrap(h0, k181);
      const cv::v_uint16x8 s1 = cv::v_mul_wrap(d1, k510) <= cv::v_mul_wrap(h1, k181);
      cv::v_store(m + x, (hi <= valMax) & cv::v_pack(s0, s1));
    }
#endif
    for (; x < bgr.cols; ++x) {
      const int b = p[3 * x], g = p[3 * x + 1], r = p[3 * x + 2];
      const int hi = std::max(b, std::max(g, r)), lo = std::min(b, std::min(g, r));
      m[x] = hi <= kGripperValMax && 510 * (hi - lo) <= 181 * hi ? 255 : 0;
    }
  }
}

std::optional<GripperFeatures> findGripper(const cv::Mat& bgr, int from, cv::Mat& mask) {
  GripperFeatures g;
  // The fingers show in the lower part of the image.
  const int first = gripperTop(bgr.rows);
  const int top = std::clamp(from < 0 ? first : from, first, bgr.rows - 1);
  // Only rows from `first` down are ever written: clear those above `top`, fill the rest.
  if (mask.size() != bgr.size() || mask.type() != CV_8U)
    mask = cv::Mat::zeros(bgr.size(), CV_8U);
  else
    mask.rowRange(first, top).setTo(0);
  g.mask = mask;
  cv::Mat lower = g.mask.rowRange(top, bgr.rows);
  darkMask(bgr.rowRange(top, bgr.rows), lower);
  static const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, {5, 5});
  cv::morphologyEx(lower, lower, cv::MORPH_OPEN, kernel);
  // Column sums of the mask (255 per pixel) give the midline; the tips come from per-side
  // row sums, all without image-sized moment passes.
  cv::Mat colSums;
  cv::reduce(lower, colSums, 0, cv::REDUCE_SUM, CV_32S);
  double m00 = 0, m10 = 0;
  for (int c = 0; c < colSums.cols; ++c) {
    const double n = colSums.at<int>(0, c) / 255.0;
    m00 += n;
    m10 += n * c;
  }
  if (m00 < 400) return std::nullopt;
  const int mid = static_cast<int>(m10 / m00);
  // Each finger's tip: its topmost row on its side of the midline, and the mean column of its
  // top 30 rows (many pixels, so edge noise averages out).
  auto tip = [&](int u0, int u1) -> std::optional<Point2> {
    u0 = std::clamp(u0, 0, bgr.cols);
    u1 = std::clamp(u1, 0, bgr.cols);
    if (u1 - u0 < 2) return std::nullopt;
    const cv::Mat side = lower.colRange(u0, u1);
    cv::Mat rowSums;
    cv::reduce(side, rowSums, 1, cv::REDUCE_SUM, CV_32S);
    int minRow = -1;
    for (int r = 0; r < rowSums.rows && minRow < 0; ++r)
      if (rowSums.at<int>(r, 0) >= 3 * 255) minRow = r;
    if (minRow < 0) return std::nullopt;
    cv::Mat cols;
    cv::reduce(side.rowRange(minRow, std::min(side.rows, minRow + 30)), cols, 0, cv::REDUCE_SUM,
               CV_32S);
    double n = 0, sum = 0;
    for (int c = 0; c < cols.cols; ++c) {
      const double k = cols.at<int>(0, c) / 255.0;
      n += k;
      sum += k * c;
    }
    if (n < 10) return std::nullopt;
    return Point2{sum / n + u0, static_cast<double>(minRow + top)};
  };
  const auto left = tip(0, mid - 8), right = tip(mid + 8, bgr.cols);
  if (!left || !right || right->u - left->u < 20) return std::nullopt;
  g.left = *left;
  g.right = *right;
  cv::dilate(lower, lower, cv::getStructuringElement(cv::MORPH_RECT, {7, 7}));
  return g;
}

void keepOrder(Point2& a, Point2& b, const Point2& prevA, const Point2& prevB) {
  if (dist(a, prevB) + dist(b, prevA) < dist(a, prevA) + dist(b, prevB)) std::swap(a, b);
}

}  // namespace rkg::executor::perception::detail
