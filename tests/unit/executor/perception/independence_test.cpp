// SPDX-License-Identifier: MIT
// Perception and the robot session know no simulator (issue 14 points 2 and 3): their sources
// include nothing from drivers/sim or drivers/mujoco and name no simulator type; object models
// come from descriptions (colour names), and every colour name makes a model.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "executor/perception/object_description.h"

namespace rkg::executor::perception {

namespace {

namespace fs = std::filesystem;

std::vector<fs::path> sources(const fs::path& dir, bool recursive) {
  std::vector<fs::path> out;
  auto take = [&](const fs::path& p) {
    if (p.extension() == ".h" || p.extension() == ".cpp") out.push_back(p);
  };
  if (recursive)
    for (const auto& e : fs::recursive_directory_iterator(dir)) take(e.path());
  else
    for (const auto& e : fs::directory_iterator(dir)) take(e.path());
  return out;
}

std::string text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void expectNoSimulator(const fs::path& file) {
  const std::string t = text(file);
  ASSERT_FALSE(t.empty()) << file;
  for (const char* banned : {"drivers/sim/", "drivers/mujoco/", "sim::", "mujoco::", "SimWorld",
                             "SceneObject", "mainColor"})
    EXPECT_EQ(t.find(banned), std::string::npos) << file << " names " << banned;
}

}  // namespace

TEST(Independence, PerceptionSourcesKnowNoSimulator) {
  const auto files = sources(fs::path(RKG_SOURCE_DIR) / "executor" / "perception", true);
  ASSERT_GE(files.size(), 5u);
  for (const fs::path& f : files) expectNoSimulator(f);
}

TEST(Independence, TheRobotSessionKnowsNoSimulator) {
  const fs::path robot = fs::path(RKG_SOURCE_DIR) / "executor" / "robot";
  for (const char* f :
       {"robot_session.h", "robot_session.cpp", "robot_actions.h", "robot_actions.cpp"})
    expectNoSimulator(robot / f);
}

TEST(ObjectDescriptions, EveryColourNameMakesAModel) {
  for (const std::string& c : colorNames()) {
    const auto m = colorModelFor(c);
    ASSERT_TRUE(m) << c;
    EXPECT_GE(m->hue, 0);
    EXPECT_LT(m->hue, 180);
    EXPECT_GT(m->hueTolerance, 0);
  }
  EXPECT_FALSE(colorModelFor("ultraviolet"));
  EXPECT_THROW(modelFor({"thing", "ultraviolet", ""}), std::invalid_argument);
  const auto lemon = describeObject("lemon");
  ASSERT_TRUE(lemon);
  EXPECT_EQ(lemon->color, "yellow");
  EXPECT_EQ(modelFor(*lemon).name, "lemon");
  EXPECT_FALSE(describeObject("unicorn"));
}

TEST(ObjectDescriptions, NeighbouringColoursDoNotOverlap) {
  // Windows of different names share no hue, so two objects of different colour names in
  // one scene are never confused by their windows alone.
  const std::vector<std::string>& names = colorNames();
  for (std::size_t i = 0; i < names.size(); ++i)
    for (std::size_t j = i + 1; j < names.size(); ++j) {
      const ColorModel a = *colorModelFor(names[i]), b = *colorModelFor(names[j]);
      int d = std::abs(a.hue - b.hue);
      d = std::min(d, 180 - d);
      EXPECT_GT(d, a.hueTolerance + b.hueTolerance) << names[i] << " / " << names[j];
    }
}

}  // namespace rkg::executor::perception
