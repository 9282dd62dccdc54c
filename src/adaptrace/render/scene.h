#pragma once
// A scene ready to render: its description, the camera and the Embree BVH built from it.

#include <adaptrace/accel/accelerator.h>
#include <adaptrace/render/camera.h>
#include <adaptrace/scene/scene_description.h>

#include <memory>

namespace adaptrace {

class Scene {
 public:
  explicit Scene(SceneDescription description);

  const SceneDescription& description() const { return *description_; }
  const Accelerator& accelerator() const { return *accelerator_; }
  const Camera& camera() const { return camera_; }
  const Material& material(int index) const { return description_->materials[index]; }

 private:
  std::unique_ptr<SceneDescription> description_;  // stable address for the accelerator
  std::unique_ptr<Accelerator> accelerator_;
  Camera camera_;
};

}  // namespace adaptrace
