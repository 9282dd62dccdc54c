// Real glTF files no one here wrote (Debian's assimp-testmodels) load as whole scenes and
// render something: the gallery's models (docs/gallery.md), small.

#include <adaptrace/render/renderer.h>
#include <adaptrace/render/scene.h>
#include <adaptrace/scene/gltf_scene.h>
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <string>

#include "test_support.h"

namespace adaptrace {
namespace {

namespace fs = std::filesystem;
const fs::path kModels = "/usr/share/assimp/models/glTF2";

struct ModelCase {
  const char* file;  // under kModels
  size_t textures;   // how many textures its materials use
};
void PrintTo(const ModelCase& c, std::ostream* out) { *out << c.file; }

class GltfModel : public ::testing::TestWithParam<ModelCase> {};

TEST_P(GltfModel, LoadsWithItsTexturesAndRendersSomething) {
  const fs::path path = kModels / GetParam().file;
  if (!fs::exists(path)) GTEST_SKIP() << path << " is missing (install assimp-testmodels)";
  SceneDescription description = LoadGltfScene(path);
  EXPECT_EQ(description.textures.size(), GetParam().textures);
  EXPECT_FALSE(description.meshes.empty());
  EXPECT_FALSE(description.point_lights.empty());
  description.image = {32, 24};
  const Scene scene(description);
  const RenderResult result = testing::RenderWith(scene, RenderSettings{}, 1);
  const Image image = result.film.ToImage();
  int lit = 0;
  for (const Rgb& p : image.pixels) {
    ASSERT_TRUE(IsFinite(p));
    lit += MaxComponent(p) > 0.01f;
  }
  EXPECT_GT(lit, 10) << "the model should cover and light some pixels";
  EXPECT_EQ(result.counts.nonfinite, 0u);
}

INSTANTIATE_TEST_SUITE_P(
    AssimpTestModels, GltfModel,
    ::testing::Values(
        ModelCase{"BoxTextured-glTF/BoxTextured.gltf", 1},
        ModelCase{"BoxTextured-glTF-Binary/BoxTextured.glb", 1},
        ModelCase{"BoxTextured-glTF-Embedded/BoxTextured.gltf", 1},
        ModelCase{"BoxTextured-glTF-pbrSpecularGlossiness/BoxTextured.gltf", 1},
        ModelCase{"BoxTextured-glTF-techniqueWebGL/BoxTextured.gltf", 0},
        // One image as sRGB base colour and as linear metallic-roughness: two textures.
        ModelCase{"BoxTexcoords-glTF/boxTexcoords.gltf", 2},
        ModelCase{"BoxBadNormals-glTF-Binary/BoxBadNormals.glb", 0},
        ModelCase{"2CylinderEngine-glTF-Binary/2CylinderEngine.glb", 0},
        ModelCase{"cameras/Cameras.gltf",
                  0},  // A base colour, a metallic-roughness and an emissive (label) texture.
        ModelCase{"ClearCoat-glTF/ClearCoatTest.gltf", 3},
        // 5 images; the 3 offsets of one and the 3 transforms of another each a texture.
        ModelCase{"textureTransform/TextureTransformTest.gltf", 9},
        ModelCase{"glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf", 0},
        ModelCase{"simple_skin/simple_skin.gltf", 0},
        ModelCase{"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_13.gltf", 0}),
    [](const ::testing::TestParamInfo<ModelCase>& info) {
      std::string name = fs::path(info.param.file).parent_path().string();
      for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      return name;
    });

}  // namespace
}  // namespace adaptrace
