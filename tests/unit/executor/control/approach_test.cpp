// SPDX-License-Identifier: MIT
// The approach in depth runs closed-loop: it measures the goal again between short moves,
// survives depth noise, holes and frames without depth, keeps its speed cap, and ends with the
// object between the fingers (the grasp that follows holds it).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <opencv2/core.hpp>

#include "drivers/sim/sim_world.h"
#include "executor/control/actions.h"

namespace rkg::executor::control {

namespace {
using drivers::sim::SimWorld;

/// A stereo camera's depth on top of the simulator's exact one: Gaussian noise, rectangular
/// holes where depth is lost, and every `dropEvery`-th frame without any depth at all.
class HoleyDepthCamera final : public drivers::Camera {
 public:
  HoleyDepthCamera(drivers::Camera& inner, unsigned seed, double sigma, int holes, int dropEvery)
      : inner_(inner), rng_(seed), sigma_(sigma), holes_(holes), dropEvery_(dropEvery) {}
  drivers::Intrinsics intrinsics() const override { return inner_.intrinsics(); }
  drivers::Frame grab() override {
    drivers::Frame f = inner_.grab();
    if (f.sequence == last_.sequence && !last_.color.empty()) return last_;
    f.depth = f.depth.clone();
    if (dropEvery_ > 0 && f.sequence % dropEvery_ == 0) {
      f.depth.setTo(0.0f);
      ++dropped;
    } else {
      cv::Mat noise(f.depth.size(), CV_32F);
      cv::randn(noise, 0.0, sigma_);
      cv::Mat valid = f.depth > 0;
      cv::add(f.depth, noise, f.depth, valid);
      std::uniform_int_distribution<int> u(0, f.depth.cols - 40), v(0, f.depth.rows - 40);
      for (int i = 0; i < holes_; ++i) f.depth(cv::Rect(u(rng_), v(rng_), 40, 40)).setTo(0.0f);
    }
    last_ = f;
    return f;
  }
  int dropped = 0;

 private:
  drivers::Camera& inner_;
  std::mt19937 rng_;
  double sigma_;
  int holes_, dropEvery_;
  drivers::Frame last_;
};

struct Rig {
  std::unique_ptr<SimWorld> world;
  perception::Perception perception;
  HoleyDepthCamera camera;

  Rig(const std::string& scene, const std::string& object, double sigma, int holes, int dropEvery)
      : world(SimWorld::fromFile(std::string(RKG_SCENES_DIR) + "/" + scene)),
        perception(models(*world, object)),
        camera(world->camera(), 7, sigma, holes, dropEvery) {}

  static std::vector<perception::ObjectModel> models(SimWorld& w, const std::string& n) {
    const auto& o = w.scene().at(n);
    return {{n, perception::ColorModel::fromRgb(o.mainColor[2], o.mainColor[1], o.mainColor[0])}};
  }
  ActionContext context() { return {world->arm(), camera, world->clock(), perception}; }

  /// Ticks `a` at 15 Hz until it ends.
  StepStatus drive(Action& a, int maxSteps = 600) {
    a.start();
    StepStatus s = StepStatus::Running;
    for (int i = 0; i < maxSteps && (s = a.step()) == StepStatus::Running; ++i)
      world->clock().sleepFor(1.0 / 15);
    return s;
  }

  /// Servoes the grasp point onto the object's centroid and the slot along its axis.
  void align(const std::string& object) {
    ServoAction servo(
        context(),
        {ConstraintSpec::make(ConstraintType::Parallel, Operand::line("gripper", "slot"),
                              Operand::line(object, "axis")),
         ConstraintSpec::make(ConstraintType::PointToPoint,
                              Operand::point("gripper", "grasp_point"),
                              Operand::point(object, "centroid"))},
        ControllerOptions{});
    ASSERT_EQ(drive(servo), StepStatus::Success) << servo.reason();
  }
};
}  // namespace

TEST(Approach, ClosedLoopOnNoisyDepthWithHolesThenGrasps) {
  Rig rig("marker_pen.json", "pen", 0.002, 12, 3);  // 2 mm noise, 12 holes, 1 frame in 3 blank
  rig.align("pen");
  const double z0 = rig.world->arm().toolIsometry().translation().z();
  ApproachOptions o;
  o.object = "pen";
  o.reach = 0.012;
  ApproachAction approach(rig.context(), o);
  const double t0 = rig.world->clock().now();
  ASSERT_EQ(rig.drive(approach), StepStatus::Success) << approach.reason();
  EXPECT_EQ(approach.reason(), "reached");
  // Closed loop: the goal was measured on many frames, and the blank ones were skipped.
  EXPECT_GT(approach.measurements(), 5);
  EXPECT_GT(approach.skippedFrames(), 0);
  EXPECT_GT(rig.camera.dropped, 0);
  // It went down by most of the way from 30 cm, at the speed cap.
  const double descent = z0 - rig.world->arm().toolIsometry().translation().z();
  EXPECT_GT(descent, 0.05);
  EXPECT_GE(approach.measurements(), o.lateralFrames);
  EXPECT_GE(rig.world->clock().now() - t0, descent / o.speed);
  GraspAction grasp(rig.context());
  EXPECT_EQ(rig.drive(grasp), StepStatus::Success) << grasp.reason();
  EXPECT_TRUE(holdingSomething(rig.world->arm()));
}

TEST(Approach, AlreadyThereIsSuccessWithoutMotion) {
  Rig rig("marker_pen.json", "pen", 0.0, 0, 0);
  rig.align("pen");
  ApproachOptions o;
  o.object = "pen";
  o.reach = -0.5;  // "stop half a metre above it": the tool is nearer than that already
  o.path = ApproachOptions::Path::Down;
  const Eigen::Vector3d p0 = rig.world->arm().toolIsometry().translation();
  ApproachAction approach(rig.context(), o);
  EXPECT_EQ(rig.drive(approach), StepStatus::Success) << approach.reason();
  EXPECT_LT((rig.world->arm().toolIsometry().translation() - p0).norm(), 1e-3);
}

TEST(Approach, AnObjectNeverSeenFails) {
  Rig rig("marker_pen.json", "pen", 0.0, 0, 0);
  rig.world->scene().at("pen").pose.translation().x() += 5.0;  // out of sight
  ApproachOptions o;
  o.object = "pen";
  ApproachAction approach(rig.context(), o);
  EXPECT_EQ(rig.drive(approach), StepStatus::Failure);
  EXPECT_EQ(approach.reason(), "pen not seen");
}

}  // namespace rkg::executor::control
