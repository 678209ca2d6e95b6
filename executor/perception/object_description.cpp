// SPDX-License-Identifier: MIT
// Colour names as HSV windows, and the descriptions of the objects the project's tasks name.
#include "executor/perception/object_description.h"

#include <stdexcept>

namespace rkg::executor::perception {

namespace {

struct NamedColor {
  const char* name;
  int hue, tolerance;
};

// Hue centres and half-widths (OpenCV hue, 2 degrees a step) that tile the saturated colours
// without gaps between neighbours that share a scene.
constexpr NamedColor kColors[] = {
    {"red", 0, 9},           {"orange", 15, 5},   {"yellow", 26, 5},
    {"yellow-green", 36, 4}, {"green", 62, 14},   {"cyan", 88, 10},
    {"blue", 109, 9},        {"purple", 138, 10}, {"magenta", 163, 7},
};

struct Described {
  const char* name;
  const char* color;
  const char* shape;
};

// The objects of the knowledge base's tasks and the scenario files (ontology/kb, the paper's
// Tables II and III): what a person would say about them. "box" is the orange cardboard box;
// a task with another box says so (scenario files: "objects": [{"name", "color"}]).
constexpr Described kObjects[] = {
    {"apple", "red", "round"},     {"lemon", "yellow", "round"},
    {"candy", "purple", "round"},  {"tennis_ball", "yellow-green", "round"},
    {"pen", "blue", "elongated"},  {"marker", "blue", "elongated"},
    {"can", "green", "cylinder"},  {"bottle", "green", "cylinder"},
    {"teabag", "orange", "box"},   {"box", "orange", "box"},
    {"drawer", "orange", "box"},   {"basket", "orange", "container"},
    {"bowl", "blue", "container"}, {"mug", "magenta", "container"},
};

}  // namespace

const std::vector<std::string>& colorNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const NamedColor& c : kColors) n.emplace_back(c.name);
    return n;
  }();
  return names;
}

std::optional<ColorModel> colorModelFor(std::string_view color) {
  for (const NamedColor& c : kColors) {
    if (color != c.name) continue;
    ColorModel m;
    m.hue = c.hue;
    m.hueTolerance = c.tolerance;
    m.satMin = 60;  // shaded coloured surfaces; the table, floor and gripper stay below
    m.valMin = 40;
    return m;
  }
  return std::nullopt;
}

std::optional<ObjectDescription> describeObject(std::string_view name) {
  for (const Described& d : kObjects)
    if (name == d.name) return ObjectDescription{d.name, d.color, d.shape};
  return std::nullopt;
}

ObjectModel modelFor(const ObjectDescription& description) {
  const auto color = colorModelFor(description.color);
  if (!color)
    throw std::invalid_argument("object " + description.name + ": unknown colour name '" +
                                description.color + "'");
  ObjectModel m;
  m.name = description.name;
  m.color = *color;
  return m;
}

}  // namespace rkg::executor::perception
