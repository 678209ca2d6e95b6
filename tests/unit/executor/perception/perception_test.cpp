// SPDX-License-Identifier: MIT
// Perception on rendered frames: features land where the pinhole model puts the objects,
// tracking follows motion, occluded containers keep their centre, lost targets are reported.
#include "executor/perception/perception.h"

#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "drivers/sim/sim_world.h"
#include "executor/perception/detail/segmentation.h"

namespace rkg::executor::perception {

namespace {
using drivers::sim::SimWorld;

std::unique_ptr<SimWorld> world(const std::string& file) {
  return SimWorld::fromFile(std::string(RKG_SCENES_DIR) + "/" + file);
}

ObjectModel model(const SimWorld& w, const std::string& name) {
  const auto* o = const_cast<SimWorld&>(w).scene().find(name);
  return {name, ColorModel::fromRgb(o->mainColor[2], o->mainColor[1], o->mainColor[0])};
}

Point2 project(SimWorld& w, const Eigen::Vector3d& world) {
  const Eigen::Vector3d c = w.camera().worldFromCamera().inverse() * world;
  const auto k = w.camera().intrinsics();
  return {k.fx * c.x() / c.z() + k.cx, k.fy * c.y() / c.z() + k.cy};
}

double distanceToLine(const Point2& p, const Point2& a, const Point2& b) {
  const double du = b.u - a.u, dv = b.v - a.v;
  return std::abs((p.u - a.u) * dv - (p.v - a.v) * du) / std::hypot(du, dv);
}

double angleBetween(const Line2& l, const Point2& a, const Point2& b) {
  const double t1 = std::atan2(l.b.v - l.a.v, l.b.u - l.a.u);
  const double t2 = std::atan2(b.v - a.v, b.u - a.u);
  double d = std::fmod(std::abs(t1 - t2), M_PI);
  return std::min(d, M_PI - d);
}

/// The pen's axis end points (body centre +- 5 cm along its axis) in the image.
std::pair<Point2, Point2> penAxis(SimWorld& w) {
  const auto& pose = w.scene().at("pen").pose;
  return {project(w, pose * Eigen::Vector3d(-0.05, 0, 0.0075)),
          project(w, pose * Eigen::Vector3d(0.05, 0, 0.0075))};
}
}  // namespace

TEST(Perception, GripperMaskWithoutHsvMatchesTheHsvWindow) {
  // The gripper's dark pixels are found in the colour image directly; they must be exactly
  // the pixels of the HSV window, for every colour (random ones, dark ones near the limits,
  // and a rendered frame with the fingers and the table's dark tiles).
  std::vector<cv::Mat> images;
  cv::Mat random(256, 256, CV_8UC3), dark(256, 256, CV_8UC3);
  cv::RNG rng(7);
  rng.fill(random, cv::RNG::UNIFORM, 0, 256);
  rng.fill(dark, cv::RNG::UNIFORM, 0, detail::kGripperValMax + 8);
  images = {random, dark, world("marker_pen.json")->camera().grab().color,
            world("composition_fruits.json")->camera().grab().color};
  for (const cv::Mat& bgr : images) {
    cv::Mat hsv, expected, got;
    cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
    cv::inRange(hsv, cv::Scalar(0, 0, 0),
                cv::Scalar(179, detail::kGripperSatMax, detail::kGripperValMax), expected);
    detail::darkMask(bgr, got);
    EXPECT_GT(cv::countNonZero(expected), 100);
    EXPECT_EQ(cv::countNonZero(expected != got), 0);
  }
}

TEST(Perception, PenAxisAndCentroidMatchTheProjection) {
  auto w = world("marker_pen.json");
  Perception p({model(*w, "pen")});
  p.update(w->camera().grab());
  ASSERT_EQ(p.state("pen"), TrackState::Tracked);
  const auto [a, b] = penAxis(*w);
  const auto axis = p.line({"pen", "axis"});
  const auto c = p.point({"pen", "centroid"});
  ASSERT_TRUE(axis && c);
  EXPECT_LT(angleBetween(*axis, a, b), 2.0 * M_PI / 180);
  EXPECT_LT(distanceToLine(*c, a, b), 2.0);
  // The centroid lies within the visible length, not at an end.
  const double along = ((c->u - a.u) * (b.u - a.u) + (c->v - a.v) * (b.v - a.v)) /
                       std::pow(std::hypot(b.u - a.u, b.v - a.v), 2);
  EXPECT_GT(along, 0.3);
  EXPECT_LT(along, 1.0);
  EXPECT_GT(p.area("pen"), 300);
}

TEST(Perception, GripperTipsEitherSideOfTheAxis) {
  auto w = world("marker_pen.json");
  Perception p({});
  p.update(w->camera().grab());
  const auto l = p.point({kGripper, "left_tip"}), r = p.point({kGripper, "right_tip"});
  ASSERT_TRUE(l && r);
  // The pads' inner faces are 42.5 mm either side of the tool axis, the tips 17 cm away.
  const double expectedHalf = 393 * (0.0425 + 0.0045) / 0.17;
  EXPECT_NEAR((r->u - l->u) / 2, expectedHalf, 12);
  EXPECT_NEAR((l->u + r->u) / 2, 313, 3);
  EXPECT_NEAR(l->v, r->v, 3);
  EXPECT_GT(l->v, 380);
  EXPECT_LT(l->v, 440);
  const auto slot = p.line({kGripper, "slot"});
  ASSERT_TRUE(slot);
  EXPECT_NEAR(slot->a.u, slot->b.u, 3);  // across the horizontal finger line
}

TEST(Perception, TracksThePenWhileTheCameraMoves) {
  auto w = world("marker_pen.json");
  Perception p({model(*w, "pen")});
  p.update(w->camera().grab());
  const Point2 before = *p.point({"pen", "centroid"});
  w->arm().sendTwist({{0.04, 0.03, 0}, {0, 0, 0.3}}, drivers::ReferenceFrame::Tool);
  for (int i = 0; i < 20; ++i) {
    w->clock().sleepFor(1.0 / 30);
    p.update(w->camera().grab());
    ASSERT_EQ(p.state("pen"), TrackState::Tracked) << "frame " << i;
  }
  w->arm().stop();
  const Point2 after = *p.point({"pen", "centroid"});
  EXPECT_GT(std::hypot(after.u - before.u, after.v - before.v), 20);
  const auto [a, b] = penAxis(*w);
  EXPECT_LT(distanceToLine(after, a, b), 2.5);
  EXPECT_LT(angleBetween(*p.line({"pen", "axis"}), a, b), 2.5 * M_PI / 180);
}

TEST(Perception, LineEndsKeepTheirOrderFrameToFrame) {
  auto w = world("marker_pen.json");
  Perception p({model(*w, "pen")});
  p.update(w->camera().grab());
  const Line2 first = *p.line({"pen", "axis"});
  w->arm().sendTwist({{0, 0, 0}, {0, 0, 0.5}}, drivers::ReferenceFrame::Tool);
  Line2 last = first;
  for (int i = 0; i < 15; ++i) {
    w->clock().sleepFor(1.0 / 30);
    p.update(w->camera().grab());
    const Line2 now = *p.line({"pen", "axis"});
    // Each end moves a little per frame; a swap would jump by the pen's length.
    EXPECT_LT(std::hypot(now.a.u - last.a.u, now.a.v - last.a.v), 25) << "frame " << i;
    last = now;
  }
}

TEST(Perception, LostTargetIsReportedNotThrown) {
  auto w = world("marker_pen.json");
  PerceptionOptions o;
  o.maxMissedFrames = 3;
  Perception p({model(*w, "pen")}, o);
  p.update(w->camera().grab());
  ASSERT_EQ(p.state("pen"), TrackState::Tracked);
  w->scene().at("pen").pose.translation() += Eigen::Vector3d(3.0, 0, 0);  // out of view
  for (int i = 0; i < 2; ++i) {
    w->clock().sleepFor(0.034);
    p.update(w->camera().grab());
  }
  EXPECT_EQ(p.state("pen"), TrackState::Predicted);
  for (int i = 0; i < 3; ++i) {
    w->clock().sleepFor(0.034);
    p.update(w->camera().grab());
  }
  EXPECT_EQ(p.state("pen"), TrackState::Lost);
  EXPECT_FALSE(p.point({"pen", "centroid"}).has_value());
  EXPECT_FALSE(p.line({"pen", "axis"}).has_value());
  EXPECT_FALSE(p.point({"nothing", "centroid"}).has_value());
  EXPECT_NO_THROW(p.update(drivers::Frame{}));  // an empty frame is a miss, not a crash
}

TEST(Perception, UnknownObjectIsNeverSeen) {
  auto w = world("marker_pen.json");
  PerceptionOptions o;
  o.maxMissedFrames = 2;
  Perception p({{"ghost", ColorModel{150, 5, 200, 255, 200, 255}}}, o);
  for (int i = 0; i < 4; ++i) {
    w->clock().sleepFor(0.034);
    p.update(w->camera().grab());
  }
  EXPECT_EQ(p.state("ghost"), TrackState::Lost);
}

TEST(Perception, RedHueWrapsAround) {
  auto w = world("marker_pen.json");
  Perception p({model(*w, "apple")});
  p.update(w->camera().grab());
  ASSERT_EQ(p.state("apple"), TrackState::Tracked);
  const Point2 c = *p.point({"apple", "centroid"});
  const Point2 expected = project(*w, w->scene().at("apple").pose.translation());
  EXPECT_LT(std::hypot(c.u - expected.u, c.v - expected.v), 4);
}

TEST(Perception, ABrownBasketRimIsNotALemon) {
  // The lemon's hue window (25 +- 9) reaches into the basket's (16 +- 9); with the lemon out of
  // view, the basket's rim must not be taken for it: a hue between the two belongs to the
  // nearer one.
  auto w = world("composition_fruits.json");
  w->scene().at("lemon").pose.translation().x() += 5;  // far off the table, out of view
  Perception p({model(*w, "lemon"), model(*w, "basket")});
  for (int i = 0; i < 5; ++i) {
    w->clock().sleepFor(0.034);
    p.update(w->camera().grab());
    EXPECT_NE(p.state("lemon"), TrackState::Tracked) << "frame " << i;
  }
  EXPECT_EQ(p.state("basket"), TrackState::Tracked);
}

TEST(Perception, OccludedBowlKeepsItsRimCentre) {
  auto w = world("lemon_bowl.json");
  Perception p({model(*w, "bowl"), model(*w, "lemon")});
  auto& bowl = w->scene().at("bowl");
  // Hold the lemon between the camera and the bowl's lower rim.
  const Eigen::Vector3d rim = bowl.pose * Eigen::Vector3d(0, 0, 0.06);
  const Eigen::Vector3d camera = w->camera().worldFromCamera().translation();
  w->scene().at("lemon").pose.translation() =
      rim + 0.55 * (camera - rim) + Eigen::Vector3d(0.0, 0.02, 0);
  p.update(w->camera().grab());
  ASSERT_EQ(p.state("bowl"), TrackState::Tracked);
  const Point2 truth = project(*w, rim);
  const Point2 center = *p.point({"bowl", "center"});
  const Point2 centroid = *p.point({"bowl", "centroid"});
  EXPECT_LT(std::hypot(center.u - truth.u, center.v - truth.v), 5);
  EXPECT_GT(std::hypot(centroid.u - truth.u, centroid.v - truth.v),
            std::hypot(center.u - truth.u, center.v - truth.v));
}

TEST(Perception, FingerCuttingTheCanRimLeavesTheCentroidSmooth) {
  // The can seen from above is a green ring (its side and rim) around a grey top. When the can
  // slides under a finger tip, the finger cuts the ring open; the centroid must still follow
  // the can rather than lose the top's area and jump towards the side.
  auto w = world("drink_can.json");
  Perception p({model(*w, "can"), model(*w, "lemon")});
  p.update(w->camera().grab());
  const auto tips = p.line({kGripper, "finger_line"});
  ASSERT_TRUE(tips);
  auto& can = w->scene().at("can").pose;
  const double topZ = can.translation().z() + 0.0595;
  auto topAt = [&](const Eigen::Vector2d& xy) {
    return project(*w, Eigen::Vector3d(xy.x(), xy.y(), topZ));
  };
  // Where the can's top must be for its centre to show at (u, v): Newton on the projection.
  auto placeAt = [&](double u, double v) {
    Eigen::Vector2d xy = can.translation().head<2>();
    for (int i = 0; i < 8; ++i) {
      const Point2 q = topAt(xy);
      Eigen::Matrix2d j;
      for (int k = 0; k < 2; ++k) {
        Eigen::Vector2d d = xy;
        d[k] += 1e-4;
        const Point2 r = topAt(d);
        j(0, k) = (r.u - q.u) / 1e-4;
        j(1, k) = (r.v - q.v) / 1e-4;
      }
      xy -= j.inverse() * Eigen::Vector2d(q.u - u, q.v - v);
    }
    can.translation().head<2>() = xy;
  };
  // Just inside the right finger tip, coming down towards the finger line.
  const double u = tips->b.u - 45;
  placeAt(u, tips->b.v - 52);
  // The can was put there in one jump, further than a track follows between frames: start
  // tracking it there, in a frame rendered after the jump.
  p.reset();
  w->clock().sleepFor(2.0 / 30);
  p.update(w->camera().grab());
  ASSERT_EQ(p.state("can"), TrackState::Tracked);
  std::optional<Point2> first, last;
  double firstTop = 0, lastTop = 0;
  for (double v = tips->b.v - 50; v <= tips->b.v - 5; v += 1.5) {
    placeAt(u, v);
    w->clock().sleepFor(1.0 / 30);
    p.update(w->camera().grab());
    ASSERT_EQ(p.state("can"), TrackState::Tracked);
    const Point2 c = *p.point({"can", "centroid"});
    const double top = topAt(can.translation().head<2>()).v;
    if (last) {
      EXPECT_NEAR(c.v - last->v, top - lastTop, 4.0) << "top at v = " << top;
      EXPECT_NEAR(c.u, last->u, 4.0) << "top at v = " << top;
    }
    if (!first) {
      first = c;
      firstTop = top;
    }
    last = c;
    lastTop = top;
  }
  // Over the whole descent (the rim's lowest point passes the tip row) it kept up with the can.
  // (The finger hides more of the can as it goes, so a little less than the top's 45 px.)
  EXPECT_GT(last->v - first->v, 0.8 * (lastTop - firstTop));
}

TEST(Perception, DepthOfObjectAndSurroundings) {
  auto w = world("drink_can.json");
  Perception p({model(*w, "can")});
  p.update(w->camera().grab());
  const double cameraHeight = w->camera().worldFromCamera().translation().z();
  const auto top = p.depth("can", 0.1), around = p.surroundDepth("can");
  ASSERT_TRUE(top && around);
  EXPECT_NEAR(*top, cameraHeight - 0.1195, 0.01);  // the can's lid
  EXPECT_NEAR(*around, cameraHeight, 0.01);        // the table
  const auto floor = p.surroundDepth("can", 0.8);
  ASSERT_TRUE(floor);
  EXPECT_GE(*floor, *around - 1e-6);
  EXPECT_NEAR(*floor, cameraHeight, 0.01);
}

TEST(Perception, MostlyOutOfViewAtTheImageBorder) {
  auto w = world("marker_pen.json");
  Perception p({model(*w, "apple")});
  p.update(w->camera().grab());
  ASSERT_EQ(p.state("apple"), TrackState::Tracked);
  EXPECT_FALSE(p.mostlyOutOfView("apple"));
  // Put the apple's centre 15 px beyond the left border: a sliver of it stays in view.
  auto& apple = w->scene().at("apple");
  const Eigen::Isometry3d t = w->camera().worldFromCamera();
  Eigen::Vector3d c = t.inverse() * apple.pose.translation();
  const auto k = w->camera().intrinsics();
  c.x() = (-15 - k.cx) / k.fx * c.z();
  apple.pose.translation() = t * c;
  for (int i = 0; i < 12 && !p.mostlyOutOfView("apple"); ++i) {
    w->clock().sleepFor(0.034);
    p.update(w->camera().grab());
  }
  EXPECT_EQ(p.state("apple"), TrackState::Tracked);
  EXPECT_TRUE(p.mostlyOutOfView("apple"));
  EXPECT_FALSE(p.mostlyOutOfView("nothing"));
}

}  // namespace rkg::executor::perception
