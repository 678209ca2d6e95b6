// SPDX-License-Identifier: MIT
// Objects whose colours the seed randomises within their named range (hue +-8 deg, saturation
// and value +-12 %), under a seeded key light, are still found by perception from the colour
// name the knowledge base gives them (issue 14 point 3): MuJoCo renders, perception looks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <mujoco/mujoco.h>

#include "drivers/mujoco/mujoco_world.h"
#include "executor/perception/object_description.h"
#include "executor/perception/perception.h"

namespace rkg::drivers::mujoco {
namespace {

namespace perception = executor::perception;

std::string sceneText(const std::string& file) {
  std::ifstream in(std::string(RKG_SCENES_DIR) + "/" + file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The first geom colour of `object` in the model (RGB 0..1).
Eigen::Vector3d colourOf(const MujocoWorld& w, const std::string& object) {
  const mjModel* m = w.model();
  for (int g = 0; g < m->ngeom; ++g)
    if (w.objectOfBody(m->geom_bodyid[g]) == object)
      return {m->geom_rgba[4 * g], m->geom_rgba[4 * g + 1], m->geom_rgba[4 * g + 2]};
  return Eigen::Vector3d::Zero();
}

/// Whether `object`'s origin projects into the image with `margin` pixels to spare.
bool inView(MujocoWorld& w, const std::string& object, double margin) {
  const Eigen::Vector3d p =
      w.camera().worldFromCamera().inverse() * w.objectPose(object).translation();
  if (p.z() <= 0.05) return false;
  const Intrinsics k = w.camera().intrinsics();
  const double u = k.fx * p.x() / p.z() + k.cx, v = k.fy * p.y() / p.z() + k.cy;
  return u > margin && v > margin && u < k.width - margin && v < k.height - margin;
}

TEST(MujocoColours, RandomisedColoursWithinTheirNameAreStillPerceived) {
  struct Case {
    const char* scene;
    std::vector<std::string> objects;
  };
  const std::vector<Case> cases = {
      {"lemon_bowl.json", {"lemon", "bowl"}},
      {"apple_basket.json", {"apple", "basket"}},
      {"composition_fruits.json", {"apple", "lemon", "candy", "basket"}},
      {"teabag_mug.json", {"teabag", "mug"}}};
  int checked = 0, recoloured = 0;
  for (const Case& c : cases) {
    const MujocoWorld asWritten(sceneText(c.scene), [] {
      WorldOptions o;
      o.cameraEnabled = false;
      return o;
    }());
    for (unsigned seed : {1u, 2u, 3u, 4u, 5u}) {
      WorldOptions o;
      o.seed = seed;
      MujocoWorld w(sceneText(c.scene), o);
      const Frame f = w.camera().grab();
      for (const std::string& name : c.objects) {
        if ((colourOf(w, name) - colourOf(asWritten, name)).cwiseAbs().maxCoeff() > 0.01)
          ++recoloured;
        // Seeded poses may put an object at the edge of the view: only those well inside count.
        if (!inView(w, name, 60)) continue;
        const auto described = perception::describeObject(name);
        ASSERT_TRUE(described) << name;
        perception::Perception p({perception::modelFor(*described)});
        p.update(f);
        ++checked;
        EXPECT_EQ(p.state(name), perception::TrackState::Tracked)
            << c.scene << " seed " << seed << ": " << name << " (" << described->color
            << ") not found";
        EXPECT_TRUE(p.point({name, "centroid"})) << c.scene << " seed " << seed << ": " << name;
      }
    }
  }
  std::printf("%d objects checked in view, %d colours changed by their seed\n", checked,
              recoloured);
  // Not vacuous: most objects were in view, and the seeds did change their colours.
  EXPECT_GE(checked, 30);
  EXPECT_GE(recoloured, 40);
}

}  // namespace
}  // namespace rkg::drivers::mujoco
