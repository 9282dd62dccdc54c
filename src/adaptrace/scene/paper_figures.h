#pragma once
// Built-in scenes that recreate the setups of the paper's figures. The paper does not give
// its geometry; these are designed in its spirit (docs/paper-figures.md describes each):
// a few spheres and quads on a floor under one quad area light, with whatever the figure
// needs to show its effect, and the figure's render settings.

#include <adaptrace/scene/scene_description.h>

#include <string>
#include <vector>

namespace adaptrace {

struct PaperFigure {
  std::string name;     // builtin:NAME, e.g. "fig3"
  std::string summary;  // what the figure shows
  SceneDescription (*make)();
};

const std::vector<PaperFigure>& PaperFigures();

}  // namespace adaptrace
