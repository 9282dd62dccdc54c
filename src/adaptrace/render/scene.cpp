#include <adaptrace/render/scene.h>

namespace adaptrace {

namespace {
// Every object needs a material; a scene without any gets one grey diffuse.
SceneDescription WithDefaultMaterial(SceneDescription description) {
  if (description.materials.empty()) description.materials.push_back(Material{.name = "default"});
  return description;
}
}  // namespace

Scene::Scene(SceneDescription description)
    : description_(std::make_unique<SceneDescription>(WithDefaultMaterial(std::move(description)))),
      accelerator_(std::make_unique<Accelerator>(*description_)),
      camera_(description_->camera, description_->image.width, description_->image.height) {}

}  // namespace adaptrace
