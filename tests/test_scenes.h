#pragma once
// Small scenes with known answers, shared by the tests.

#include <adaptrace/scene/scene_description.h>

namespace adaptrace::testing {

// A camera at the origin looking down -z with a 90 degree field of view.
inline SceneDescription EmptyScene(int width = 8, int height = 8) {
  SceneDescription scene;
  scene.name = "test";
  scene.camera.eye = {0, 0, 0};
  scene.camera.target = {0, 0, -1};
  scene.camera.up = {0, 1, 0};
  scene.camera.vertical_fov_degrees = 90;
  scene.image = {width, height};
  scene.materials.push_back(Material{.name = "white", .diffuse = Rgb(0.5f)});
  return scene;
}

}  // namespace adaptrace::testing
