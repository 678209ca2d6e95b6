// SPDX-License-Identifier: MIT
// The eye-in-hand camera: intrinsics, frame timing, and that objects appear where the pinhole
// model puts them, with depth.
#include "drivers/sim/sim_world.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

namespace rkg::drivers::sim {

TEST(SimCamera, D405LikeIntrinsics) {
  auto w = SimWorld::fromFile(std::string(RKG_SCENES_DIR) + "/marker_pen.json");
  const Intrinsics k = w->camera().intrinsics();
  EXPECT_EQ(k.width, 640);
  EXPECT_EQ(k.height, 480);
  EXPECT_NEAR(k.fx, 393, 1e-9);
  EXPECT_NEAR(k.cx, 313, 1e-9);
  EXPECT_NEAR(k.cy, 241, 1e-9);
}

TEST(SimCamera, NewFrameOncePerPeriod) {
  auto w = SimWorld::fromFile(std::string(RKG_SCENES_DIR) + "/marker_pen.json");
  const Frame a = w->camera().grab();
  const Frame b = w->camera().grab();
  EXPECT_EQ(a.sequence, b.sequence);
  w->clock().sleepFor(0.034);  // the first 1 ms step past the frame period
  const Frame c = w->camera().grab();
  EXPECT_EQ(c.sequence, a.sequence + 1);
  EXPECT_NEAR(c.timestamp - a.timestamp, 1.0 / 30.0, 1e-9);
  EXPECT_EQ(c.color.type(), CV_8UC3);
  EXPECT_EQ(c.depth.type(), CV_32F);
}

TEST(SimCamera, ObjectAppearsAtItsProjection) {
  auto w = SimWorld::fromFile(std::string(RKG_SCENES_DIR) + "/marker_pen.json");
  const Frame f = w->camera().grab();
  const Intrinsics k = w->camera().intrinsics();
  const Eigen::Vector3d apple = w->scene().at("apple").pose.translation();
  const Eigen::Vector3d top =
      w->camera().worldFromCamera().inverse() * (apple + Eigen::Vector3d(0, 0, 0.036));
  const int u = int(k.fx * top.x() / top.z() + k.cx), v = int(k.fy * top.y() / top.z() + k.cy);
  ASSERT_TRUE(u > 5 && u < 635 && v > 5 && v < 475);
  const cv::Vec3b px = f.color.at<cv::Vec3b>(v, u);
  EXPECT_GT(px[2], 120);  // red apple (BGR)
  EXPECT_LT(px[1], 80);
  EXPECT_NEAR(f.depth.at<float>(v, u), top.z(), 0.01);
  // The table around is grey, and at the camera's height below.
  const float tableDepth = f.depth.at<float>(20, 20);
  EXPECT_NEAR(tableDepth, w->camera().worldFromCamera().translation().z(), 0.02);
}

TEST(SimCamera, FingersShowAtTheBottom) {
  auto w = SimWorld::fromFile(std::string(RKG_SCENES_DIR) + "/marker_pen.json");
  const Frame f = w->camera().grab();
  cv::Mat grey;
  cv::cvtColor(f.color, grey, cv::COLOR_BGR2GRAY);
  // Dark fingers either side of the image centre line near the bottom edge.
  EXPECT_LT(grey.at<std::uint8_t>(440, 209), 80);
  EXPECT_LT(grey.at<std::uint8_t>(440, 417), 80);
  EXPECT_GT(grey.at<std::uint8_t>(440, 313), 120);  // the gap between the fingers
}

}  // namespace rkg::drivers::sim
