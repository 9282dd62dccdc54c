// Scene bounds and --frame's camera placement (framing.h).

#include <adaptrace/scene/framing.h>
#include <adaptrace/util/errors.h>
#include <gtest/gtest.h>

#include <cmath>

namespace adaptrace {
namespace {

TEST(SceneBounds, CoversEveryObjectSweptOverTheShutterButNotTheLights) {
  SceneDescription scene;
  EXPECT_TRUE(SceneBounds(scene).Empty());
  scene.spheres.push_back({{0, 1, 0}, 0.5f, 0, {2, 0, 0}});  // moves to x = 2 by close
  scene.quads.push_back({{-3, 0, -1}, {1, 0, 0}, {0, 0, 1}, 0});
  TriangleMesh mesh;
  mesh.positions = {{0, 0, 5}, {1, 0, 5}, {0, 1, 5}, {100, 100, 100}};  // the last unused
  mesh.triangles = {{0, 1, 2}};
  scene.meshes.push_back(mesh);
  scene.quad_lights.push_back({{-50, 50, -50}, {1, 0, 0}, {0, 0, 1}, Rgb(1.0f)});
  const Bounds b = SceneBounds(scene);
  ASSERT_FALSE(b.Empty());
  EXPECT_EQ(b.min, Vec3(-3, 0, -1));
  EXPECT_EQ(b.max, Vec3(2.5f, 1.5f, 5));
  EXPECT_EQ(FormatBounds(b), "[-3, 0, -1] to [2.5, 1.5, 5]");
  // A shorter shutter sweeps less.
  scene.camera.shutter_close = 0.5f;
  EXPECT_EQ(SceneBounds(scene).max.x, 1.5f);
}

TEST(FrameBounds, KeepsTheDirectionAndFitsTheBoxInTheNarrowerAngle) {
  Bounds box;
  box.Add({10, 0, 0});
  box.Add({14, 2, 4});
  for (const auto& [width, height] : {std::pair{640, 480}, std::pair{200, 400}}) {
    CameraDescription camera;
    camera.eye = {0, 0, 0};
    camera.target = {0, 0, -2};  // looking down -z, away from the box
    camera.vertical_fov_degrees = 40;
    camera.focus_distance = 3;
    FrameBounds(box, width, height, camera);
    const Vec3 centre(12, 1, 2);
    EXPECT_EQ(camera.target, centre);
    const Vec3 direction = Normalize(camera.target - camera.eye);
    EXPECT_NEAR(direction.z, -1, 1e-6f);
    EXPECT_EQ(camera.focus_distance, 0) << "focus on the target";
    // Every corner of the box is inside the view cone of the narrower half-angle.
    const double half_v = 20 * kPi / 180;
    const double half = std::min(half_v, std::atan(std::tan(half_v) * width / height));
    for (int corner = 0; corner < 8; ++corner) {
      const Vec3 p(corner & 1 ? 14 : 10, corner & 2 ? 2 : 0, corner & 4 ? 4 : 0);
      const float cosine = Dot(Normalize(p - camera.eye), direction);
      EXPECT_GE(cosine, std::cos(half) - 1e-5) << corner;
    }
    // And the box's sphere just fits: no farther than needed.
    EXPECT_NEAR(Length(camera.eye - centre), Length(Vec3(2, 1, 2)) / std::sin(half), 1e-3);
  }
  CameraDescription camera;
  EXPECT_THROW(FrameBounds(Bounds{}, 64, 48, camera), InputError);
}

}  // namespace
}  // namespace adaptrace
