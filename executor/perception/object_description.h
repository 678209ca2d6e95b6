// SPDX-License-Identifier: MIT
// What a task says about an object (colour name, shape class) and the appearance model
// perception builds from it: the one way object models are made, never from a simulator.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "executor/perception/perception.h"

namespace rkg::executor::perception {

/// An object as the knowledge base describes it. `color` is one of colorNames(); `shape` a
/// shape class ("elongated", "round", "cylinder", "box", "container"), informative for now.
struct ObjectDescription {
  std::string name;
  std::string color;
  std::string shape;
};

/// The colour names perception understands, each a hue range (OpenCV hue 0-179) with the
/// saturation and value floor of a coloured surface under the workcell's lighting.
const std::vector<std::string>& colorNames();
/// The HSV window of a colour name; nothing for an unknown name.
std::optional<ColorModel> colorModelFor(std::string_view color);

/// The description of a named object of the project's tasks (the names the knowledge base and
/// the scenario files use: "lemon" is yellow and round, "can" green and a cylinder, ...);
/// nothing for a name it does not know. A task's own description takes precedence.
std::optional<ObjectDescription> describeObject(std::string_view name);

/// The appearance model of a described object. Throws std::invalid_argument for a colour name
/// not in colorNames().
ObjectModel modelFor(const ObjectDescription& description);

}  // namespace rkg::executor::perception
