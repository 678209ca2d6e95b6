// SPDX-License-Identifier: MIT
// The wrist camera, rendered headless through EGL: geometry (pinhole projection and depth),
// noise and holes, latency and dropped frames, seeded colour randomisation.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "drivers/mujoco/mujoco_world.h"

namespace rkg::drivers::mujoco {
namespace {

std::string sceneText(const std::string& file) {
  std::ifstream in(std::string(RKG_SCENES_DIR) + "/" + file);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The can's lid centre (its top, 61.5 mm above the can's centre) in the camera frame.
Eigen::Vector3d lidInCamera(MujocoWorld& world) {
  const Eigen::Vector3d lid = world.objectPose("can") * Eigen::Vector3d(0, 0, 0.0615);
  return world.camera().worldFromCamera().inverse() * lid;
}

TEST(MujocoCamera, TheCanAppearsWhereThePinholeProjectionPutsIt) {
  MujocoWorld world(sceneText("drink_can.json"));
  MujocoCamera& camera = world.camera();
  camera.setIdeal(true);
  const Frame f = camera.renderNow();
  const Intrinsics k = camera.intrinsics();
  ASSERT_EQ(f.color.cols, 640);
  ASSERT_EQ(f.color.rows, 480);
  ASSERT_EQ(f.depth.type(), CV_32F);
  const Eigen::Vector3d p = lidInCamera(world);
  ASSERT_GT(p.z(), 0.1);
  const double u = k.fx * p.x() / p.z() + k.cx, v = k.fy * p.y() / p.z() + k.cy;
  // The lid is the only surface at its depth: a disc whose centroid is its centre's image.
  double su = 0, sv = 0, n = 0;
  for (int y = 0; y < f.depth.rows; ++y)
    for (int x = 0; x < f.depth.cols; ++x)
      if (std::abs(f.depth.at<float>(y, x) - p.z()) < 0.0015) {
        su += x;
        sv += y;
        ++n;
      }
  ASSERT_GT(n, 100);
  EXPECT_NEAR(su / n, u, 2.5);
  EXPECT_NEAR(sv / n, v, 2.5);
  // Its area is the lid's (radius 27 mm) seen from its distance.
  const double area = 3.14159 * std::pow(0.027 * k.fx / p.z(), 2);
  EXPECT_NEAR(n, area, 0.2 * area);
  // Depth there is the distance along the optical axis; the colour is the lid's grey.
  EXPECT_NEAR(f.depth.at<float>(int(std::lround(v)), int(std::lround(u))), p.z(), 0.003);
  const cv::Vec3b c = f.color.at<cv::Vec3b>(int(std::lround(v)), int(std::lround(u)));
  EXPECT_LT(std::abs(int(c[0]) - int(c[2])), 30);
  // The table far below: depth greater than the lid's by about the can's height.
  EXPECT_GT(f.depth.at<float>(30, 30), p.z() + 0.08);
}

TEST(MujocoCamera, NoiseAndHolesAreThereAndSeeded) {
  MujocoWorld a(sceneText("drink_can.json"));
  MujocoWorld b(sceneText("drink_can.json"));
  const Frame fa = a.camera().renderNow(), fb = b.camera().renderNow();
  a.camera().setIdeal(true);
  const Frame ideal = a.camera().renderNow();
  // Holes: some pixels without depth (the can's occlusion edge, speckles), not most.
  const double holes = 1.0 - cv::countNonZero(fa.depth) / double(fa.depth.total());
  EXPECT_GT(holes, 0.001);
  EXPECT_LT(holes, 0.1);
  EXPECT_EQ(cv::countNonZero(ideal.depth), int(ideal.depth.total()));
  // Depth noise on the table: small, not zero.
  cv::Mat diff;
  cv::absdiff(fa.depth, ideal.depth, diff);
  cv::Mat valid = fa.depth > 0;
  const double meanNoise = cv::mean(diff, valid)[0];
  EXPECT_GT(meanNoise, 1e-5);
  EXPECT_LT(meanNoise, 3e-3);
  // Pixel noise, and the same seed gives the same frame.
  EXPECT_GT(cv::norm(fa.color, ideal.color, cv::NORM_L1), 0);
  EXPECT_EQ(cv::norm(fa.color, fb.color, cv::NORM_L1), 0);
}

TEST(MujocoCamera, LatencyAndDroppedFrames) {
  WorldOptions o;
  o.camera.latency = 0.1;
  o.camera.dropRate = 0.3;
  o.camera.fps = 30;
  MujocoWorld world(sceneText("drink_can.json"), o);
  MujocoCamera& camera = world.camera();
  long frames = 0, lastSequence = 0;
  int repeats = 0;
  for (int i = 0; i < 60; ++i) {
    world.clock().sleepFor(1.0 / 30);
    const Frame f = camera.grab();
    // A frame is at least the latency old.
    if (world.clock().now() < 0.2) continue;
    EXPECT_LE(f.timestamp, world.clock().now() - 0.1 + 1e-9);
    EXPECT_GE(f.timestamp, world.clock().now() - 0.1 - 2.0 / 30 - 0.3);
    if (f.sequence == lastSequence)
      ++repeats;
    else
      ++frames;
    lastSequence = f.sequence;
  }
  // About 30 % of the slots are dropped; the previous frame stays then.
  EXPECT_GT(repeats, 6);
  EXPECT_LT(repeats, 32);
  // Grabbing again within a slot returns the same frame.
  EXPECT_EQ(camera.grab().sequence, camera.grab().sequence);
}

TEST(MujocoCamera, SeedsChangeLightAndColourWithinTheColoursName) {
  WorldOptions o1, o2;
  o1.seed = 1;
  o2.seed = 2;
  MujocoWorld a(sceneText("drink_can.json"), o1), b(sceneText("drink_can.json"), o2);
  EXPECT_NE(a.mjcf(), b.mjcf());
  // The can stays green: hue within 8 degrees of the file's (40, 165, 70) = 134 degrees.
  for (MujocoWorld* w : {&a, &b}) {
    const std::string& x = w->mjcf();
    const auto at = x.find("name=\"can_0\"");
    ASSERT_NE(at, std::string::npos);
    const auto rgba = x.find("rgba=\"", at);
    std::istringstream in(x.substr(rgba + 6, 60));
    double r, g, bl;
    in >> r >> g >> bl;
    cv::Mat px(1, 1, CV_32FC3, cv::Scalar(bl, g, r)), hsv;
    cv::cvtColor(px, hsv, cv::COLOR_BGR2HSV);
    EXPECT_NEAR(hsv.at<cv::Vec3f>(0, 0)[0], 134.0, 8.5);
  }
}

}  // namespace
}  // namespace rkg::drivers::mujoco
