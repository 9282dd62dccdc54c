#pragma once
// Built-in scenes of the four cases where the paper's probe tests lose a whole feature
// (DESIGN.md, "Measured"), each with a featureless twin that is the same scene without the
// feature, so that how much of the feature a render keeps can be measured:
//   wires       thin occluders between the floor and an area light: a wire grid whose gaps
//               let the corner test see every corner of the light
//   fast        a small sphere crossing the frame during the shutter: the five test times
//               of adaptive motion blur rarely see it
//   glint       a small bright light reflected in a rough glossy floor: four lobe probes
//               rarely find it
//   grating     thin stripes on a floor seen at a grazing angle: sub-pixel detail the four
//               antialiasing probes alias on
// Each comes with the paper's method for its effect, which is what fails there.

#include <adaptrace/scene/scene_description.h>

#include <string>
#include <vector>

namespace adaptrace {

struct HardCase {
  std::string name;     // builtin:NAME; the twin is builtin:NAME-featureless
  std::string summary;  // what the feature is and which probe misses it
  Effect effect;        // the effect whose method is at stake
  SceneDescription (*make)(bool with_feature);
};

const std::vector<HardCase>& HardCases();

}  // namespace adaptrace
