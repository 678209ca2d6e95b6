// SPDX-License-Identifier: MIT
// Per-frame segmentation of the named objects and the gripper, KLT prediction between frames,
// and the feature look-up that constraints use.
#include "executor/perception/perception.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "executor/perception/detail/segmentation.h"

namespace rkg::executor::perception {

ColorModel ColorModel::fromRgb(int r, int g, int b, int hueTolerance) {
  cv::Mat px(1, 1, CV_8UC3, cv::Scalar(b, g, r)), hsv;
  cv::cvtColor(px, hsv, cv::COLOR_BGR2HSV);
  const cv::Vec3b h = hsv.at<cv::Vec3b>(0, 0);
  ColorModel m;
  m.hue = h[0];
  m.hueTolerance = hueTolerance;
  m.satMin = std::max(40, static_cast<int>(h[1]) / 2);
  m.valMin = 40;
  return m;
}

const char* trackStateName(TrackState s) {
  switch (s) {
    case TrackState::Unseen:
      return "unseen";
    case TrackState::Tracked:
      return "tracked";
    case TrackState::Predicted:
      return "predicted";
    case TrackState::Lost:
      return "lost";
  }
  return "unknown";
}

namespace {
Point2 shifted(Point2 p, cv::Point2f d) { return {p.u + d.x, p.v + d.y}; }

double quantile(std::vector<float>& v, double q) {
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}
}  // namespace

struct Perception::Impl {
  struct Track {
    ObjectModel model;
    int hueBelow = 0, hueAbove = 0;  ///< hue reach of its colour window (detail::hueWindows)
    TrackState state = TrackState::Unseen;
    int missed = 0;
    bool seenThisFrame = false;
    detail::BlobFeatures blob;
    std::optional<Point2> center;
    cv::Rect roi;
    cv::Mat mask;  ///< full-image mask of the blob in the last frame it was seen (may be empty)
    cv::Rect maskRect;  ///< where `mask` may be non-zero
    std::vector<cv::Point2f> kltPoints;
    cv::Point2f flow;  ///< median KLT flow into the last frame (zero when unknown)
    // Depth statistics are measured on first use after a frame (most control steps need none).
    bool depthPending = false;           ///< seen in a frame with depth not measured yet
    std::vector<float> depths;           ///< sampled depths of the blob
    std::vector<cv::Point> depthPixels;  ///< where each sample was taken
    std::optional<double> surround;
    std::vector<float> around;  ///< depths of the ring around the blob
    double peakArea = 0;        ///< largest segmented area so far
    int centerHeld = 0;         ///< consecutive frames the centre was carried by the flow
    // The outline-fitted centre is fitted on first use after a frame (fitCenter).
    bool centerPending = false;             ///< seen in the last frame, centre not fitted yet
    long centerFrame = -1;                  ///< `frames` when `center` was last settled
    std::optional<Point2> centerBefore;     ///< the centre of the frame before, when fitted
    std::optional<cv::Point2f> centerFlow;  ///< this frame's KLT flow, when known
    bool atBorder = false;
  };

  PerceptionOptions options;
  std::vector<Track> tracks;
  std::optional<detail::GripperFeatures> gripper;
  int gripperMissed = 0;
  cv::Mat prevGrey, grey;  ///< swapped each frame so their buffers are reused
  cv::Mat colour;          ///< the current frame's colour image (shared)
  cv::Mat hsv;             ///< full-size buffer, valid inside `hsvDone` only
  std::vector<cv::Rect> hsvDone;

  /// `hsv` over `r`, converted from the colour image unless a converted region holds it.
  cv::Mat hsvRegion(const cv::Rect& r) {
    for (const cv::Rect& d : hsvDone)
      if ((d & r) == r) return hsv(r);
    cv::Mat dst = hsv(r);
    cv::cvtColor(colour(r), dst, cv::COLOR_BGR2HSV);
    hsvDone.push_back(r);
    return dst;
  }
  std::vector<cv::Rect> greyDone;  ///< where `grey` holds this frame (greyRegion)
  /// Pixels around a region that KLT's pyramid and windows may read (its window plus one).
  static constexpr int kKltBorder = 16;

  /// Converts `grey` over `r` grown by `border` (clipped to the image) from the colour image,
  /// unless a converted region holds it.
  void greyRegion(const cv::Rect& region, int border) {
    const cv::Rect r = cv::Rect(region.x - border, region.y - border, region.width + 2 * border,
                                region.height + 2 * border) &
                       cv::Rect(0, 0, grey.cols, grey.rows);
    for (const cv::Rect& d : greyDone)
      if ((d & r) == r) return;
    cv::Mat dst = grey(r);
    cv::cvtColor(colour(r), dst, cv::COLOR_BGR2GRAY);
    greyDone.push_back(r);
  }

  /// Where KLT follows a track's points into the next frame: around the points, on a multiple
  /// of 4 (see update), with a margin for the window at every level and for the last flow.
  cv::Rect kltRegion(const Track& t) const {
    const cv::Rect box = cv::boundingRect(t.kltPoints);
    const int margin = 48 + 4 * static_cast<int>(std::ceil(std::hypot(t.flow.x, t.flow.y)));
    const int x0 = std::max(0, (box.x - margin) & ~3), y0 = std::max(0, (box.y - margin) & ~3);
    return cv::Rect(x0, y0, box.br().x + margin - x0, box.br().y + margin - y0) &
           cv::Rect(0, 0, grey.cols, grey.rows);
  }
  cv::Mat depthFrame;   ///< depth of the last frame (shared with the frame, not copied)
  cv::Mat occluders;    ///< reused per-blob occluder buffer
  cv::Mat gripperMask;  ///< reused full-size gripper mask (findGripper fills it)
  // KLT buffers reused from frame to frame.
  std::vector<cv::Point2f> kltFrom, kltTo;
  std::vector<std::uint8_t> kltStatus;
  std::vector<float> kltErr, kltDu, kltDv;
  long lastSequence = -1;
  long frames = 0;  ///< frames processed

  Track* find(const std::string& name) {
    for (auto& t : tracks)
      if (t.model.name == name) return &t;
    return nullptr;
  }
  const Track* find(const std::string& name) const {
    for (const auto& t : tracks)
      if (t.model.name == name) return &t;
    return nullptr;
  }

  void update(const drivers::Frame& frame);
  void segment(Track& t, const cv::Mat& hsv, const cv::Mat& grey, cv::Point2f flow, bool hasFlow);
  void measureDepth(Track& t, const cv::Mat& depth);
  void fitCenter(Track& t);
  /// The track with its outline-fitted centre brought up to date (it is fitted lazily).
  const Track* withCenter(const std::string& name) {
    Track* t = find(name);
    if (t && t->centerPending) fitCenter(*t);
    return t;
  }
  /// The track with its depth statistics brought up to date (they are measured lazily).
  const Track* withDepth(const std::string& name) {
    Track* t = find(name);
    if (t && t->depthPending) {
      t->depthPending = false;
      if (!depthFrame.empty()) measureDepth(*t, depthFrame);
    }
    return t;
  }
};

void Perception::Impl::update(const drivers::Frame& frame) {
  if (frame.color.empty() || frame.color.type() != CV_8UC3) {
    for (auto& t : tracks) {
      ++t.missed;
      if (t.state != TrackState::Unseen || t.missed > options.maxMissedFrames)
        t.state = t.missed > options.maxMissedFrames ? TrackState::Lost : TrackState::Predicted;
    }
    return;
  }
  if (frame.sequence == lastSequence && !grey.empty()) return;
  lastSequence = frame.sequence;
  // HSV only where an object is looked for (each track's region), into buffers reused from
  // frame to frame; the gripper's dark pixels are found in the colour image directly.
  colour = frame.color;
  if (hsv.size() != colour.size()) hsv.create(colour.size(), CV_8UC3);
  hsvDone.clear();
  // Grey likewise only where it is used: KLT regions (this frame's, and the next frame's,
  // which this frame is the previous image of) and the boxes corners are seeded in.
  std::swap(grey, prevGrey);
  if (grey.size() != colour.size()) grey.create(colour.size(), CV_8U);
  greyDone.clear();

  // Near the last tips when they are known (the fingers move only when the gripper does); a
  // miss there falls back to the whole lower part of the image.
  const int lowest = detail::gripperTop(hsv.rows);
  int from = lowest;
  if (gripper)
    from = std::max(lowest, static_cast<int>(std::min(gripper->left.v, gripper->right.v)) - 40);
  gripper = detail::findGripper(colour, from, gripperMask);
  if (!gripper && from > lowest) gripper = detail::findGripper(colour, lowest, gripperMask);
  gripperMissed = gripper ? 0 : gripperMissed + 1;

  // KLT per track, on the region around its points only: the pyramids and the derivatives are
  // built for that region, not for the whole frame. The region starts on a multiple of 4 (the
  // pyramid's top level is 1/4 scale), so inside it its levels hold the whole frame's pixels
  // (only a few border pixels differ), and its margin covers the window at every level plus
  // the motion the last flow suggests.
  std::vector<cv::Point2f> flows(tracks.size());
  std::vector<bool> hasFlow(tracks.size(), false);
  if (options.useKlt && !prevGrey.empty() && prevGrey.size() == grey.size()) {
    for (size_t i = 0; i < tracks.size(); ++i) {
      Track& t = tracks[i];
      if (t.kltPoints.size() < 3) continue;
      const cv::Rect region = kltRegion(t);
      greyRegion(region, kKltBorder);
      const cv::Point2f origin(static_cast<float>(region.x), static_cast<float>(region.y));
      kltFrom.clear();
      for (const cv::Point2f& p : t.kltPoints) kltFrom.push_back(p - origin);
      cv::calcOpticalFlowPyrLK(prevGrey(region), grey(region), kltFrom, kltTo, kltStatus, kltErr,
                               cv::Size(15, 15), 2);
      kltDu.clear();
      kltDv.clear();
      for (size_t k = 0; k < kltFrom.size(); ++k)
        if (kltStatus[k]) {
          kltDu.push_back(kltTo[k].x - kltFrom[k].x);
          kltDv.push_back(kltTo[k].y - kltFrom[k].y);
        }
      if (kltDu.size() >= 3) {
        flows[i] = {static_cast<float>(quantile(kltDu, 0.5)),
                    static_cast<float>(quantile(kltDv, 0.5))};
        hasFlow[i] = true;
      }
    }
  }
  for (size_t i = 0; i < tracks.size(); ++i) tracks[i].flow = hasFlow[i] ? flows[i] : cv::Point2f();
  for (size_t i = 0; i < tracks.size(); ++i) segment(tracks[i], hsv, grey, flows[i], hasFlow[i]);

  // Outline-fitted centres are fitted on first use after a frame (most constraints use other
  // features); what the fit is checked against is kept now: the centre of the frame before,
  // when one was fitted then, carried by this frame's flow.
  ++frames;
  for (size_t i = 0; i < tracks.size(); ++i) {
    Track& t = tracks[i];
    t.centerBefore = t.centerFrame == frames - 1 ? t.center : std::nullopt;
    t.centerFlow = hasFlow[i] ? std::optional<cv::Point2f>(flows[i]) : std::nullopt;
    t.center.reset();
    t.centerPending = t.seenThisFrame;
    if (!t.seenThisFrame) t.centerFrame = frames;
  }
  // The next frame's KLT regions in this frame's grey (its previous image then).
  if (options.useKlt)
    for (const Track& t : tracks)
      if (t.kltPoints.size() >= 3) greyRegion(kltRegion(t), kKltBorder);
  depthFrame.release();
  for (auto& t : tracks) t.depthPending = false;
  if (!frame.depth.empty() && frame.depth.type() == CV_32F) depthFrame = frame.depth;
  if (!depthFrame.empty())
    for (auto& t : tracks)
      if (t.seenThisFrame) t.depthPending = true;
}

void Perception::Impl::fitCenter(Track& t) {
  t.centerPending = false;
  t.centerFrame = frames;
  // The fit needs every other blob's mask (and the gripper's) as occluders; only the region
  // around the blob matters.
  const cv::Rect roi = cv::Rect(t.blob.bbox.x - 4, t.blob.bbox.y - 4, t.blob.bbox.width + 8,
                                t.blob.bbox.height + 8) &
                       cv::Rect(0, 0, grey.cols, grey.rows);
  // One reused full-size buffer; only `roi` is cleared and filled, and only the blob's
  // outline (inside roi) is looked up in it.
  if (occluders.size() != grey.size()) occluders = cv::Mat::zeros(grey.size(), CV_8U);
  cv::Mat local = occluders(roi);
  local.setTo(0);
  if (gripper) local |= gripper->mask(roi);
  for (const auto& o : tracks)
    if (&o != &t && o.seenThisFrame && !o.mask.empty()) local |= o.mask(roi);
  cv::dilate(local, local, cv::getStructuringElement(cv::MORPH_RECT, {5, 5}));
  const auto fitted = detail::unoccludedCenter(t.blob.contour, occluders, grey.size());
  // An ellipse fitted to a partly hidden outline can flip between solutions from one frame
  // to the next; a rigid object's centre moves with the object's KLT flow. A fit that
  // disagrees with that prediction is replaced by it (for up to maxCenterHold frames: the
  // flow drifts slowly); a fit that agrees again re-anchors it.
  std::optional<Point2> predicted;
  if (t.centerBefore && t.centerFlow) predicted = shifted(*t.centerBefore, *t.centerFlow);
  const bool agrees =
      fitted && predicted &&
      std::hypot(fitted->u - predicted->u, fitted->v - predicted->v) <= options.maxCenterJump;
  if (predicted && !agrees && t.centerHeld < options.maxCenterHold) {
    t.center = predicted;
    ++t.centerHeld;
  } else {
    t.center = fitted;
    t.centerHeld = 0;
  }
}

void Perception::Impl::segment(Track& t, const cv::Mat& hsv, const cv::Mat& grey, cv::Point2f flow,
                               bool flowKnown) {
  t.seenThisFrame = false;
  const bool tracking = t.state == TrackState::Tracked || t.state == TrackState::Predicted;
  const cv::Rect image(0, 0, hsv.cols, hsv.rows);
  cv::Rect roi = image;
  Point2 predicted = t.blob.centroid;
  if (tracking) {
    if (flowKnown) predicted = shifted(predicted, flow);
    // The search region: the last box moved by the KLT flow, with a margin that grows with
    // the motion (fewer pixels to convert and threshold than a fixed worst case); without a
    // flow (KLT lost the points: a large jump) the worst case.
    const int margin = static_cast<int>(
        flowKnown ? std::min(options.maxJump, 30.0 + 2.0 * std::hypot(flow.x, flow.y))
                  : options.maxJump);
    roi = cv::Rect(t.roi.x + static_cast<int>(flow.x) - margin,
                   t.roi.y + static_cast<int>(flow.y) - margin, t.roi.width + 2 * margin,
                   t.roi.height + 2 * margin) &
          image;
    if (roi.area() == 0) roi = image;
  }
  const cv::Mat mask = detail::colorMask(hsvRegion(roi), t.model.color, t.hueBelow, t.hueAbove);
  const auto comps = detail::findComponents(mask, roi.tl(), t.model.minArea / 4);
  // The object: the component nearest the prediction (or the largest on first sight), pooled
  // with the other pieces close to it, as an occluder may cut an object in two.
  int best = -1;
  double bestScore = 1e18;
  for (size_t i = 0; i < comps.size(); ++i) {
    double score;
    const Point2 c = comps[i].centroid();
    if (tracking) {
      score = std::hypot(c.u - predicted.u, c.v - predicted.v);
      if (score > options.maxJump + std::hypot(t.roi.width, t.roi.height) / 2) continue;
    } else {
      score = -comps[i].moments.m00;
    }
    if (score < bestScore) {
      bestScore = score;
      best = static_cast<int>(i);
    }
  }
  std::vector<const detail::Component*> parts;
  if (best >= 0) {
    const cv::Rect anchor = tracking ? t.roi : cv::boundingRect(comps[best].contour);
    const double reach = std::hypot(anchor.width, anchor.height) / 2 + 8;
    const Point2 centre = tracking ? predicted : comps[best].centroid();
    double total = 0;
    for (const auto& c : comps) {
      const Point2 p = c.centroid();
      if (&c == &comps[best] || std::hypot(p.u - centre.u, p.v - centre.v) < reach) {
        parts.push_back(&c);
        total += c.moments.m00;
      }
    }
    if (total < t.model.minArea) parts.clear();
  }
  if (parts.empty()) {
    ++t.missed;
    if (tracking && flowKnown) {
      detail::BlobFeatures& b = t.blob;
      for (Point2* p : {&b.centroid, &b.endA, &b.endB, &b.longA, &b.longB, &b.shortA, &b.shortB})
        *p = shifted(*p, flow);
      t.roi.x += static_cast<int>(flow.x);
      t.roi.y += static_cast<int>(flow.y);
      for (auto& p : t.kltPoints) p += flow;
    }
    if (t.missed > options.maxMissedFrames)
      t.state = TrackState::Lost;
    else if (tracking)
      t.state = TrackState::Predicted;
    t.mask.release();
    return;
  }
  // A finger that cuts a ring-shaped outline open (a can's rim) would drop the ring's inside
  // from the filled outline and move the centroid by a large part of the object's size.
  const std::optional<detail::Component> pockets =
      gripper ? detail::enclosedWith(parts, gripper->mask) : std::nullopt;
  if (pockets) parts.push_back(&*pockets);
  detail::BlobFeatures blob = detail::describe(parts);
  if (tracking) {
    detail::keepOrder(blob.endA, blob.endB, t.blob.endA, t.blob.endB);
    detail::keepOrder(blob.longA, blob.longB, t.blob.longA, t.blob.longB);
    detail::keepOrder(blob.shortA, blob.shortB, t.blob.shortA, t.blob.shortB);
  }
  t.blob = std::move(blob);
  t.roi = t.blob.bbox;
  t.peakArea = std::max(t.peakArea, t.blob.area);
  t.atBorder = t.blob.bbox.x <= 1 || t.blob.bbox.y <= 1 || t.blob.bbox.br().x >= hsv.cols - 1 ||
               t.blob.bbox.br().y >= hsv.rows - 1;
  t.state = TrackState::Tracked;
  t.missed = 0;
  t.seenThisFrame = true;
  // The full-size mask is kept between frames; only what was drawn last time is cleared.
  if (t.mask.size() != hsv.size())
    t.mask = cv::Mat::zeros(hsv.size(), CV_8U);
  else
    t.mask(t.maskRect).setTo(0);
  t.maskRect = (t.blob.bbox + cv::Size(1, 1)) & cv::Rect(0, 0, hsv.cols, hsv.rows);
  for (const detail::Component* p : parts)
    if (!p->contour.empty())
      cv::drawContours(t.mask, std::vector<std::vector<cv::Point>>{p->contour}, 0, cv::Scalar(255),
                       cv::FILLED);
  if (options.useKlt) {
    // Re-seed the corners that KLT follows into the next frame.
    const cv::Rect box = (t.blob.bbox + cv::Size(1, 1)) & cv::Rect(0, 0, hsv.cols, hsv.rows);
    std::vector<cv::Point2f> corners;
    cv::Mat inner;
    cv::erode(t.mask(box), inner, cv::Mat());
    greyRegion(box, 4);  // the corner filters read a few pixels around the box
    cv::goodFeaturesToTrack(grey(box), corners, 20, 0.01, 4, inner);
    for (auto& c : corners) c += cv::Point2f(static_cast<float>(box.x), static_cast<float>(box.y));
    t.kltPoints = std::move(corners);
  }
}

void Perception::Impl::measureDepth(Track& t, const cv::Mat& depth) {
  t.depths.clear();
  t.depthPixels.clear();
  const cv::Rect box = t.blob.bbox & cv::Rect(0, 0, depth.cols, depth.rows);
  const int step = std::max(1, static_cast<int>(std::sqrt(box.area() / 400.0)));
  for (int y = box.y; y < box.y + box.height; y += step)
    for (int x = box.x; x < box.x + box.width; x += step)
      if (t.mask.at<std::uint8_t>(y, x)) {
        const float d = depth.at<float>(y, x);
        if (d > 0) {
          t.depths.push_back(d);
          t.depthPixels.emplace_back(x, y);
        }
      }
  // The surface around the blob: a ring 6 to 16 px out, away from the gripper.
  cv::Mat outer, inner;
  const cv::Rect ring = cv::Rect(box.x - 16, box.y - 16, box.width + 32, box.height + 32) &
                        cv::Rect(0, 0, depth.cols, depth.rows);
  cv::dilate(t.mask(ring), outer, cv::getStructuringElement(cv::MORPH_ELLIPSE, {33, 33}));
  cv::dilate(t.mask(ring), inner, cv::getStructuringElement(cv::MORPH_ELLIPSE, {13, 13}));
  std::vector<float> around;
  for (int y = 0; y < ring.height; y += 2)
    for (int x = 0; x < ring.width; x += 2) {
      if (!outer.at<std::uint8_t>(y, x) || inner.at<std::uint8_t>(y, x)) continue;
      if (gripper && gripper->mask.at<std::uint8_t>(y + ring.y, x + ring.x)) continue;
      const float d = depth.at<float>(y + ring.y, x + ring.x);
      if (d > 0) around.push_back(d);
    }
  t.surround.reset();
  t.around.clear();
  if (around.size() >= 10) {
    t.surround = quantile(around, 0.5);
    t.around = std::move(around);
  }
}

Perception::Perception(std::vector<ObjectModel> objects, const PerceptionOptions& options)
    : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
  for (auto& o : objects) addObject(o);
}

Perception::~Perception() = default;
Perception::Perception(Perception&&) noexcept = default;
Perception& Perception::operator=(Perception&&) noexcept = default;

void Perception::addObject(const ObjectModel& model) {
  if (impl_->find(model.name)) return;
  Impl::Track t;
  t.model = model;
  impl_->tracks.push_back(std::move(t));
  std::vector<ColorModel> colours;
  for (const auto& k : impl_->tracks) colours.push_back(k.model.color);
  const auto windows = detail::hueWindows(colours);
  for (size_t i = 0; i < windows.size(); ++i)
    std::tie(impl_->tracks[i].hueBelow, impl_->tracks[i].hueAbove) = windows[i];
}

bool Perception::knows(const std::string& object) const {
  return object == kGripper || impl_->find(object) != nullptr;
}

void Perception::update(const drivers::Frame& frame) { impl_->update(frame); }

void Perception::reset() {
  for (auto& t : impl_->tracks) {
    Impl::Track fresh;
    fresh.model = std::move(t.model);
    fresh.hueBelow = t.hueBelow;
    fresh.hueAbove = t.hueAbove;
    t = std::move(fresh);
  }
  impl_->gripper.reset();
  impl_->prevGrey.release();
  impl_->grey.release();
  impl_->lastSequence = -1;
}

TrackState Perception::state(const std::string& object) const {
  if (object == kGripper) {
    if (impl_->gripper) return TrackState::Tracked;
    return impl_->gripperMissed > impl_->options.maxMissedFrames ? TrackState::Lost
                                                                 : TrackState::Unseen;
  }
  const Impl::Track* t = impl_->find(object);
  return t ? t->state : TrackState::Lost;
}

std::optional<Point2> Perception::point(const FeatureRef& ref) const {
  if (ref.object == kGripper) {
    if (!impl_->gripper) return std::nullopt;
    const auto& g = *impl_->gripper;
    if (ref.feature == "left_tip") return g.left;
    if (ref.feature == "right_tip") return g.right;
    if (ref.feature == "grasp_point")
      return Point2{(g.left.u + g.right.u) / 2, (g.left.v + g.right.v) / 2};
    return std::nullopt;
  }
  const Impl::Track* t = impl_->find(ref.object);
  if (!t || (t->state != TrackState::Tracked && t->state != TrackState::Predicted))
    return std::nullopt;
  const auto& b = t->blob;
  if (ref.feature == "centroid") return b.centroid;
  if (ref.feature == "center") {
    const Impl::Track* c = impl_->withCenter(ref.object);
    return c->center ? *c->center : b.centroid;
  }
  if (ref.feature == "end_a") return b.endA;
  if (ref.feature == "end_b") return b.endB;
  return std::nullopt;
}

std::optional<Line2> Perception::line(const FeatureRef& ref) const {
  if (ref.object == kGripper) {
    if (!impl_->gripper) return std::nullopt;
    const auto& g = *impl_->gripper;
    if (ref.feature == "finger_line") return Line2{g.left, g.right};
    if (ref.feature == "slot") {
      const Point2 m{(g.left.u + g.right.u) / 2, (g.left.v + g.right.v) / 2};
      const double du = g.right.u - g.left.u, dv = g.right.v - g.left.v;
      const double n = std::hypot(du, dv);
      // Across the finger line, pointing up the image, 100 px long.
      return Line2{m, {m.u + 100 * dv / n, m.v - 100 * du / n}};
    }
    return std::nullopt;
  }
  const Impl::Track* t = impl_->find(ref.object);
  if (!t || (t->state != TrackState::Tracked && t->state != TrackState::Predicted))
    return std::nullopt;
  const auto& b = t->blob;
  if (ref.feature == "axis") return Line2{b.endA, b.endB};
  if (ref.feature == "long_axis") return Line2{b.longA, b.longB};
  if (ref.feature == "short_axis") return Line2{b.shortA, b.shortB};
  return std::nullopt;
}

double Perception::area(const std::string& object) const {
  const Impl::Track* t = impl_->find(object);
  return t && t->seenThisFrame ? t->blob.area : 0.0;
}

bool Perception::mostlyOutOfView(const std::string& object) const {
  const Impl::Track* t = impl_->find(object);
  return t && t->seenThisFrame && t->atBorder && t->blob.area < t->peakArea / 3;
}

std::optional<double> Perception::depth(const std::string& object, double q) const {
  const Impl::Track* t = impl_->withDepth(object);
  if (!t || t->depths.empty()) return std::nullopt;
  std::vector<float> d = t->depths;
  return quantile(d, std::clamp(q, 0.0, 1.0));
}

std::optional<std::array<double, 3>> Perception::nearestSurfacePoint(const std::string& object,
                                                                     const drivers::Intrinsics& k,
                                                                     double fraction) const {
  const Impl::Track* t = impl_->withDepth(object);
  if (!t || t->depths.size() < 5) return std::nullopt;
  std::vector<float> d = t->depths;
  // Everything within 4 mm of the nearest quantile: a flat top is taken whole, not a biased
  // sliver of it.
  const double cut = quantile(d, std::clamp(fraction, 0.01, 1.0)) + 0.004;
  std::array<double, 3> sum{0, 0, 0};
  int n = 0;
  for (size_t i = 0; i < t->depths.size(); ++i) {
    const double z = t->depths[i];
    if (z > cut) continue;
    sum[0] += (t->depthPixels[i].x - k.cx) / k.fx * z;
    sum[1] += (t->depthPixels[i].y - k.cy) / k.fy * z;
    sum[2] += z;
    ++n;
  }
  if (n == 0) return std::nullopt;
  return std::array<double, 3>{sum[0] / n, sum[1] / n, sum[2] / n};
}

std::optional<double> Perception::surroundDepth(const std::string& object) const {
  const Impl::Track* t = impl_->withDepth(object);
  if (!t) return std::nullopt;
  return t->surround;
}

std::optional<double> Perception::surroundDepth(const std::string& object, double q) const {
  const Impl::Track* t = impl_->withDepth(object);
  if (!t || t->around.empty()) return std::nullopt;
  std::vector<float> d = t->around;
  return quantile(d, std::clamp(q, 0.0, 1.0));
}

}  // namespace rkg::executor::perception
