#include <adaptrace/scene/hard_cases.h>

namespace adaptrace {

namespace {

// A floor under one square light, seen from above at an angle, 320 x 240 like the figures.
SceneDescription Floor(const char* name, bool with_feature) {
  SceneDescription scene;
  scene.name = std::string("builtin:") + name + (with_feature ? "" : "-featureless");
  scene.camera.eye = {0, 3.2f, 6.0f};
  scene.camera.target = {0, 0.4f, 0};
  scene.camera.vertical_fov_degrees = 40;
  scene.image = {320, 240};
  scene.ambient = {0.02f, 0.02f, 0.02f};
  scene.max_depth = 4;
  const int floor = scene.AddMaterial({.name = "floor", .diffuse = {0.75f, 0.75f, 0.7f}});
  scene.quads.push_back({{-8, 0, -6}, {0, 0, 14}, {16, 0, 0}, floor});
  return scene;
}

// A grid of wires 2 cm thick, 12 cm apart, half-way between the floor and a 1.6 m light:
// every floor point under it is partly shadowed, yet from most of them all four corners of
// the light are visible through the gaps.
SceneDescription Wires(bool with_feature) {
  SceneDescription scene = Floor("wires", with_feature);
  scene.quad_lights.push_back({{-0.8f, 4.0f, -0.8f}, {1.6f, 0, 0}, {0, 0, 1.6f}, {12, 12, 11}});
  const int wire = scene.AddMaterial({.name = "wire", .diffuse = {0.2f, 0.2f, 0.22f}});
  if (with_feature) {
    constexpr float kThickness = 0.02f, kPitch = 0.12f, kHeight = 1.6f, kHalf = 1.5f;
    for (float c = -kHalf; c <= kHalf + 1e-4f; c += kPitch) {
      // One wire along x and one along z, facing down (the light is above).
      scene.quads.push_back({{-kHalf, kHeight, c}, {2 * kHalf, 0, 0}, {0, 0, kThickness}, wire});
      scene.quads.push_back(
          {{c, kHeight + 0.001f, -kHalf}, {kThickness, 0, 0}, {0, 0, 2 * kHalf}, wire});
    }
  }
  scene.render.shadows = {Method::kFpm, 256, 0.01f};
  return scene;
}

// A glowing 6 cm ball crossing 4 m of the frame in one shutter interval, over a static
// ball: each pixel of its streak sees it for about 3% of the shutter.
SceneDescription Fast(bool with_feature) {
  SceneDescription scene = Floor("fast", with_feature);
  scene.quad_lights.push_back({{-0.6f, 4.0f, -0.6f}, {1.2f, 0, 0}, {0, 0, 1.2f}, {16, 16, 15}});
  const int glow =
      scene.AddMaterial({.name = "glow", .diffuse = {0.9f, 0.9f, 0.9f}, .emission = {12, 11, 9}});
  const int blue = scene.AddMaterial({.name = "blue", .diffuse = {0.12f, 0.2f, 0.8f}});
  scene.spheres.push_back({{1.2f, 0.5f, -0.5f}, 0.5f, blue});
  if (with_feature) scene.spheres.push_back({{-2.0f, 0.9f, 1.0f}, 0.06f, glow, {4.0f, 0, 0}});
  scene.render.motion = {Method::kAdaptive, 256, 0.01f};
  return scene;
}

// A rough glossy floor with a 10 cm light of high radiance above it and a large dim one:
// the small light's glint covers a few pixels of the floor, which lobe samples rarely hit.
SceneDescription Glint(bool with_feature) {
  SceneDescription scene = Floor("glint", with_feature);
  scene.materials[0] = {.name = "glossy floor",
                        .diffuse = {0.1f, 0.1f, 0.1f},
                        .reflective = {0.6f, 0.6f, 0.6f},
                        .roughness = 0.2f};
  scene.quad_lights.push_back({{-3, 5.0f, -4}, {6, 0, 0}, {0, 0, 2}, {1.5f, 1.5f, 1.4f}});
  if (with_feature)
    scene.quad_lights.push_back(
        {{-0.05f, 1.2f, -1.55f}, {0.1f, 0, 0}, {0, 0, 0.1f}, {800, 780, 700}});
  const int red = scene.AddMaterial({.name = "red", .diffuse = {0.8f, 0.12f, 0.1f}});
  scene.spheres.push_back({{1.6f, 0.5f, -0.8f}, 0.5f, red});
  scene.render.glossy = {Method::kAdaptive, 256, 0.05f};
  return scene;
}

// Dark stripes 1 cm wide every 5 cm across a light floor, running away from a camera that
// looks along the floor: towards the horizon several stripes share a pixel.
SceneDescription Grating(bool with_feature) {
  SceneDescription scene = Floor("grating", with_feature);
  scene.camera.eye = {0, 0.6f, 6.0f};
  scene.camera.target = {0.3f, 0.2f, 0};
  scene.quad_lights.push_back({{-1, 4.0f, -1}, {2, 0, 0}, {0, 0, 2}, {10, 10, 9}});
  const int dark = scene.AddMaterial({.name = "stripe", .diffuse = {0.05f, 0.05f, 0.08f}});
  if (with_feature)
    for (float x = -4; x <= 4; x += 0.05f)
      scene.quads.push_back({{x, 0.001f, -6}, {0, 0, 12}, {0.01f, 0, 0}, dark});
  scene.render.aa = {Method::kTum, 256, 0.05f};
  return scene;
}

}  // namespace

const std::vector<HardCase>& HardCases() {
  static const std::vector<HardCase> cases = {
      {"wires", "thin occluders under an area light (FPM's corner test sees through)",
       Effect::kShadows, Wires},
      {"fast", "a small ball crossing the frame (adaptive motion's 5 test times miss it)",
       Effect::kMotion, Fast},
      {"glint", "a small bright light in a rough glossy floor (4 lobe probes miss it)",
       Effect::kGlossy, Glint},
      {"grating", "sub-pixel stripes at a grazing angle (TUM's 4 probes alias)", Effect::kAa,
       Grating},
  };
  return cases;
}

}  // namespace adaptrace
