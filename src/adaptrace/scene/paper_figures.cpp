#include <adaptrace/scene/paper_figures.h>

namespace adaptrace {

namespace {

// The stage every figure shares: a camera looking down at a floor and a back wall,
// 320 x 240 so a full comparison stays quick, and one quad light facing down.
SceneDescription Stage(const char* name, float light_size, Rgb light_radiance) {
  SceneDescription scene;
  scene.name = std::string("builtin:") + name;
  scene.camera.eye = {0, 2.4f, 7.0f};
  scene.camera.target = {0, 0.8f, 0};
  scene.camera.vertical_fov_degrees = 42;
  scene.image = {320, 240};
  scene.background = {0.0f, 0.0f, 0.0f};
  scene.ambient = {0.02f, 0.02f, 0.02f};
  scene.max_depth = 4;
  const int floor = scene.AddMaterial({.name = "floor", .diffuse = {0.75f, 0.75f, 0.7f}});
  const int wall = scene.AddMaterial({.name = "wall", .diffuse = {0.5f, 0.55f, 0.65f}});
  scene.quads.push_back({{-7, 0, -4}, {0, 0, 11}, {14, 0, 0}, floor});
  scene.quads.push_back({{-7, 0, -4}, {14, 0, 0}, {0, 7, 0}, wall});
  const float half = 0.5f * light_size;
  scene.quad_lights.push_back(
      {{-half, 4.2f, 0.5f - half}, {light_size, 0, 0}, {0, 0, light_size}, light_radiance});
  return scene;
}

// Objects with sharp silhouettes and contrasting colours: plenty of edges to antialias and
// shadows with penumbrae.
void AddPaperObjects(SceneDescription& scene) {
  const int red = scene.AddMaterial({.name = "red",
                                     .diffuse = {0.8f, 0.12f, 0.1f},
                                     .specular = {0.25f, 0.25f, 0.25f},
                                     .shininess = 40});
  const int blue = scene.AddMaterial({.name = "blue", .diffuse = {0.12f, 0.2f, 0.8f}});
  const int yellow = scene.AddMaterial({.name = "yellow", .diffuse = {0.85f, 0.75f, 0.15f}});
  scene.spheres.push_back({{-1.7f, 0.8f, 0.6f}, 0.8f, red});
  scene.spheres.push_back({{1.6f, 0.55f, 1.2f}, 0.55f, blue});
  // A thin upright card and a small box top: straight edges, long thin shadows.
  scene.quads.push_back({{0.1f, 0.0f, -1.0f}, {0.9f, 0, -0.5f}, {0, 1.8f, 0}, yellow});
  scene.quads.push_back({{-0.4f, 0.7f, 1.9f}, {0.7f, 0, 0}, {0, 0, -0.7f}, blue});
}

// Fig. 1 / figs. 3-4: antialiasing, with four soft-shadow samples per point "to give it
// something to antialias". Fig. 1 is the same with eps 0.01.
SceneDescription Figure3() {
  SceneDescription scene = Stage("fig3", 1.2f, {16, 16, 15});
  AddPaperObjects(scene);
  scene.render.aa = {Method::kTum, 256, 0.05f};
  scene.render.shadows = {Method::kUniform, 4, 0.01f};
  return scene;
}

SceneDescription Figure1() {
  SceneDescription scene = Figure3();
  scene.name = "builtin:fig1";
  scene.render.aa = {Method::kFum, 256, 0.01f};
  return scene;
}

// Figs. 5-6: soft shadows from a medium light.
SceneDescription Figure5() {
  SceneDescription scene = Stage("fig5", 1.4f, {14, 14, 13});
  AddPaperObjects(scene);
  scene.render.shadows = {Method::kTpm, 256, 0.01f};
  return scene;
}

// Fig. 2: a much bigger light, where shadow SQM bands.
SceneDescription Figure2() {
  SceneDescription scene = Stage("fig2", 3.2f, {4, 4, 3.8f});
  AddPaperObjects(scene);
  scene.name = "builtin:fig2";
  scene.render.shadows = {Method::kSqm, 256, 0.01f};
  return scene;
}

// Figs. 7 and 9: glossy reflection: a brushed-metal sphere and a glossy floor strip that
// reflect the coloured objects.
SceneDescription Figure7() {
  SceneDescription scene = Stage("fig7", 1.2f, {16, 16, 15});
  AddPaperObjects(scene);
  const int metal = scene.AddMaterial({.name = "brushed metal",
                                       .diffuse = {0.03f, 0.03f, 0.03f},
                                       .reflective = {0.8f, 0.8f, 0.8f},
                                       .roughness = 0.15f});
  const int lacquer = scene.AddMaterial({.name = "glossy floor",
                                         .diffuse = {0.15f, 0.15f, 0.15f},
                                         .reflective = {0.5f, 0.5f, 0.5f},
                                         .roughness = 0.08f});
  scene.spheres.push_back({{0.0f, 0.9f, 0.3f}, 0.9f, metal});
  scene.quads.push_back({{-3.5f, 0.002f, 2.8f}, {7, 0, 0}, {0, 0, -2.2f}, lacquer});
  scene.render.glossy = {Method::kAdaptive, 256, 0.05f};
  return scene;
}

// Figs. 8 and 10: motion blur: large spheres moving sideways and up during the shutter
// ("I made sure the objects are large enough").
SceneDescription Figure8() {
  SceneDescription scene = Stage("fig8", 1.2f, {16, 16, 15});
  const int red = scene.AddMaterial({.name = "red", .diffuse = {0.8f, 0.12f, 0.1f}});
  const int green = scene.AddMaterial({.name = "green", .diffuse = {0.15f, 0.7f, 0.2f}});
  const int blue = scene.AddMaterial({.name = "blue", .diffuse = {0.12f, 0.2f, 0.8f}});
  scene.spheres.push_back({{-2.2f, 0.7f, 0.8f}, 0.7f, red, {1.2f, 0, 0}});
  scene.spheres.push_back({{0.3f, 0.6f, 1.0f}, 0.6f, green, {0, 0.8f, 0}});
  scene.spheres.push_back({{1.8f, 0.5f, 0.0f}, 0.5f, blue});  // static, for contrast
  scene.render.motion = {Method::kAdaptive, 256, 0.01f};
  return scene;
}

// Fig. 11: antialiasing TUM with adaptive glossy, four constant shadow samples per point.
SceneDescription Figure11() {
  SceneDescription scene = Figure7();
  scene.name = "builtin:fig11";
  scene.render.aa = {Method::kTum, 256, 0.05f};
  scene.render.glossy = {Method::kAdaptive, 256, 0.05f};
  scene.render.shadows = {Method::kUniform, 4, 0.01f};
  return scene;
}

// Fig. 12: antialiasing FUM with shadows FPM.
SceneDescription Figure12() {
  SceneDescription scene = Figure5();
  scene.name = "builtin:fig12";
  scene.render.aa = {Method::kFum, 256, 0.05f};
  scene.render.shadows = {Method::kFpm, 256, 0.01f};
  return scene;
}

}  // namespace

const std::vector<PaperFigure>& PaperFigures() {
  static const std::vector<PaperFigure> figures = {
      {"fig1", "fig. 1: antialiasing FUM with eps 0.01 (figure 3's scene)", Figure1},
      {"fig2", "fig. 2: a big light, soft shadows SQM with eps 0.01 (banding)", Figure2},
      {"fig3", "figs. 3-4: antialiasing, with 4 soft-shadow samples per point", Figure3},
      {"fig5", "figs. 5-6: soft shadows", Figure5},
      {"fig7", "figs. 7, 9: glossy reflection", Figure7},
      {"fig8", "figs. 8, 10: motion blur", Figure8},
      {"fig11", "fig. 11: antialiasing TUM + adaptive glossy, 4 shadow samples", Figure11},
      {"fig12", "fig. 12: antialiasing FUM + soft shadows FPM", Figure12},
  };
  return figures;
}

}  // namespace adaptrace
