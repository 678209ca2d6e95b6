// SPDX-License-Identifier: MIT
// Scene files: every shipped file parses; settling, containers, drawers, randomisation.
#include "drivers/sim/scene.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace rkg::drivers::sim {

TEST(Scene, EveryShippedSceneFileParses) {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(RKG_SCENES_DIR)) {
    if (entry.path().extension() != ".json") continue;
    SCOPED_TRACE(entry.path().string());
    const Scene s = Scene::load(entry.path().string());
    EXPECT_FALSE(s.objects.empty());
    for (const auto& o : s.objects) {
      EXPECT_FALSE(o.mesh.faces.empty()) << o.name;
      auto [lo, hi] = o.bounds();
      EXPECT_GE(lo.z(), -1e-9) << o.name << " sinks into the table";
    }
    ++files;
  }
  EXPECT_GE(files, 6);
}

TEST(Scene, ObjectsGivenByXYRestOnTheTable) {
  const Scene s = Scene::fromJson(R"({"objects": [
    {"name": "ball", "position": [0.5, 0.1],
     "parts": [{"shape": "sphere", "radius": 0.03}]}]})");
  EXPECT_NEAR(s.objects[0].pose.translation().z(), 0.03, 1e-3);
}

TEST(Scene, RejectsBadDocuments) {
  EXPECT_THROW(Scene::fromJson("{"), SceneError);
  EXPECT_THROW(Scene::fromJson(R"({"objects": [{"name": "x", "parts": []}]})"), SceneError);
  EXPECT_THROW(Scene::fromJson(R"({"objects": [{"name": "x", "parts": [{"shape": "torus"}]}]})"),
               SceneError);
  EXPECT_THROW(Scene::fromJson(R"({"objects": [
      {"name": "a", "parts": [{"shape": "sphere", "radius": 0.01}]},
      {"name": "a", "parts": [{"shape": "sphere", "radius": 0.01}]}]})"),
               SceneError);
  EXPECT_THROW(Scene::load("/nonexistent/scene.json"), SceneError);
}

TEST(Scene, ClosedMeshNormalsPointOutward) {
  for (const Mesh& m : {makeBox({0.1, 0.2, 0.3}, 2), makeEllipsoid({0.03, 0.02, 0.04}),
                        makeCylinder(0.02, 0.1, 16, 3)}) {
    for (const Face& f : m.faces) {
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (int i : f.vertices) c += m.vertices[i];
      c /= double(f.vertices.size());
      EXPECT_GT(f.normal.dot(c), 0.0);
    }
  }
}

TEST(Scene, DroppedObjectLandsInsideContainer) {
  Scene s = Scene::load(std::string(RKG_SCENES_DIR) + "/lemon_bowl.json");
  SceneObject& lemon = s.at("lemon");
  const SceneObject& bowl = s.at("bowl");
  EXPECT_FALSE(s.isInside("lemon", "bowl"));
  lemon.pose.translation() = bowl.pose.translation() + Eigen::Vector3d(0.01, -0.01, 0.2);
  s.settle(lemon);
  EXPECT_TRUE(s.isInside("lemon", "bowl"));
  EXPECT_EQ(s.containerOf("lemon"), "bowl");
  EXPECT_EQ(lemon.restingIn, "bowl");
  // It rests on the bowl's floor, not on the table.
  auto [lo, hi] = lemon.bounds();
  EXPECT_NEAR(lo.z(), 0.006, 1e-3);
}

TEST(Scene, DropBesideContainerLandsOnTable) {
  Scene s = Scene::load(std::string(RKG_SCENES_DIR) + "/lemon_bowl.json");
  SceneObject& lemon = s.at("lemon");
  lemon.pose.translation() = s.at("bowl").pose.translation() + Eigen::Vector3d(0.2, 0, 0.2);
  s.settle(lemon);
  EXPECT_EQ(s.containerOf("lemon"), "");
  EXPECT_NEAR(lemon.bounds().first.z(), 0.0, 1e-6);
}

TEST(Scene, DrawerCarriesItsContents) {
  Scene s = Scene::load(std::string(RKG_SCENES_DIR) + "/drawer_ball.json");
  SceneObject& drawer = s.at("drawer");
  ASSERT_TRUE(drawer.joint.has_value());
  EXPECT_TRUE(s.isInside("tennis_ball", "drawer"));
  const Eigen::Vector3d before = s.at("tennis_ball").pose.translation();
  s.setJointPosition(drawer, 0.1);
  const Eigen::Vector3d after = s.at("tennis_ball").pose.translation();
  EXPECT_NEAR(after.x() - before.x(), -0.1, 1e-9);
  s.setJointPosition(drawer, 5.0);
  EXPECT_NEAR(drawer.joint->position, drawer.joint->limit, 1e-12);
  EXPECT_TRUE(s.isInside("tennis_ball", "drawer"));
}

TEST(Scene, RandomizeIsReproducibleAndBounded) {
  Scene a = Scene::load(std::string(RKG_SCENES_DIR) + "/marker_pen.json");
  Scene b = a, c = a;
  const Eigen::Vector3d p0 = a.at("pen").pose.translation();
  a.randomize(5);
  b.randomize(5);
  c.randomize(6);
  EXPECT_TRUE(a.at("pen").pose.isApprox(b.at("pen").pose));
  EXPECT_FALSE(a.at("pen").pose.isApprox(c.at("pen").pose));
  EXPECT_LE((a.at("pen").pose.translation() - p0).cwiseAbs().maxCoeff(), 0.03 + 1e-12);
  // The apple has no jitter and stays put.
  EXPECT_TRUE(a.at("apple").pose.isApprox(
      Scene::load(std::string(RKG_SCENES_DIR) + "/marker_pen.json").at("apple").pose));
}

}  // namespace rkg::drivers::sim
