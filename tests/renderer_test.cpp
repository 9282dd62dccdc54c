#include <adaptrace/render/integrator.h>
#include <adaptrace/render/pixel_estimator.h>
#include <adaptrace/render/renderer.h>
#include <adaptrace/render/sample_streams.h>
#include <adaptrace/scene/builtin_scenes.h>
#include <gtest/gtest.h>

#include <cstring>

#include "test_support.h"

namespace adaptrace {
namespace {

SceneDescription SmallDefaultScene() {
  SceneDescription scene = MakeBuiltinScene("default");
  scene.image = {96, 72};
  return scene;
}

using testing::SameBits;

TEST(Renderer, ImageIsBitIdenticalForOneAndTwoThreadsAndAnyTileSize) {
  const Scene scene(SmallDefaultScene());
  RenderOptions options;
  options.seed = 11;
  options.threads = 1;
  const RenderResult one = Render(scene, options);
  options.threads = 2;
  const RenderResult two = Render(scene, options);
  options.tile_size = 7;
  const RenderResult odd_tiles = Render(scene, options);
  EXPECT_TRUE(SameBits(one.film, two.film));
  EXPECT_TRUE(SameBits(one.film, odd_tiles.film));
  EXPECT_EQ(one.rays().total(), two.rays().total());
}

TEST(Renderer, CountsOneCameraRayPerPixelAndSumsThePerPixelCounts) {
  const Scene scene(SmallDefaultScene());
  const RenderResult result = Render(scene, RenderOptions{});
  EXPECT_EQ(result.rays().camera, 96u * 72u);
  EXPECT_GT(result.rays().shadow, 0u);
  EXPECT_GT(result.rays().reflection, 0u);  // the mirror sphere is in view
  BasicRayCounts<uint64_t> sum;
  for (int y = 0; y < 72; ++y)
    for (int x = 0; x < 96; ++x) sum += result.film.rays(x, y);
  EXPECT_EQ(sum.total(), result.rays().total());
}

TEST(Renderer, DefaultSceneIsLitAndFinite) {
  const Scene scene(SmallDefaultScene());
  const RenderResult result = Render(scene, RenderOptions{});
  double total = 0;
  for (int y = 0; y < 72; ++y)
    for (int x = 0; x < 96; ++x) {
      ASSERT_TRUE(IsFinite(result.film.colour(x, y)));
      total += Luminance(result.film.colour(x, y));
    }
  EXPECT_GT(total / (96 * 72), 0.05);
}

// With every effect off the renderer traces one camera ray per pixel in packets across the
// row and does not derive the random streams, since nothing draws from them. Shading each
// pixel alone through PixelEstimator (which derives every stream) must give the same bits:
// were a feature to draw random numbers with its effect off, this fails.
TEST(Renderer, OneRayPixelsEqualThePixelEstimatorWithItsStreams) {
  for (const bool extras : {false, true}) {
    SceneDescription description = MakeBuiltinScene("default");
    if (extras) {  // a point light, a glass ball and a glossy-capable mirror
      description.point_lights.push_back({{2.5f, 3.0f, 2.0f}, Rgb(6.0f)});
      const int glass = description.AddMaterial(
          {.name = "glass", .diffuse = Rgb(0.0f), .transmissive = Rgb(0.9f), .ior = 1.5f});
      description.spheres.push_back({{0.2f, 0.45f, 1.8f}, 0.45f, glass});
      description.materials[3].roughness = 0.2f;
    }
    description.image = {40, 30};
    description.render = {};
    const Scene scene(description);
    RenderOptions options;
    options.seed = 5;
    options.threads = 1;
    options.settings = description.render;
    const RenderResult result = Render(scene, options);
    const PixelEstimator estimator(scene, options.settings, options.seed);
    ASSERT_TRUE(estimator.OneRayPerPixel());
    int differing = 0;
    for (int y = 0; y < 30; ++y)
      for (int x = 0; x < 40; ++x) {
        PixelCounts counts;
        const Rgb colour = estimator.Estimate(x, y, counts);
        differing += std::memcmp(&colour, &result.film.colour(x, y), sizeof(Rgb)) != 0;
        EXPECT_EQ(counts.rays.total(), result.film.rays(x, y).total()) << x << " " << y;
      }
    EXPECT_EQ(differing, 0) << (extras ? "with extras" : "default");
  }
}

// Camera samples and bounces pass no derived stream to shading that does not draw (hard
// shadows, mirror reflection; DrawsFromPaths). Shading with any stream must then give the
// same bits, in a scene with every kind of surface; with sampled soft shadows it must not.
TEST(Integrator, ShadingThatDoesNotDrawGivesTheSameBitsWhateverThePathStream) {
  SceneDescription description = MakeBuiltinScene("default");
  description.point_lights.push_back({{2.5f, 3.0f, 2.0f}, Rgb(6.0f)});
  const int glass = description.AddMaterial(
      {.name = "glass", .diffuse = Rgb(0.0f), .transmissive = Rgb(0.9f), .ior = 1.5f});
  description.spheres.push_back({{0.2f, 0.45f, 1.8f}, 0.45f, glass});
  description.materials[3].roughness = 0.2f;  // rough, but glossy is off: a mirror
  description.image = {40, 30};
  description.camera.aperture_radius = 0.1f;
  const Scene scene(description);
  for (const bool soft_shadows : {false, true}) {
    RenderSettings settings;  // aa, motion and dof sample the camera ray, not the path
    settings.aa = {Method::kUniform, 4};
    settings.dof = {Method::kUniform, 4};
    if (soft_shadows) settings.shadows = {Method::kUniform, 4};
    const Integrator integrator(scene, settings);
    EXPECT_EQ(integrator.DrawsFromPaths(), soft_shadows);
    const PixelSampler sampler(settings);
    int differing = 0, lit = 0;
    for (int y = 0; y < 30; ++y)
      for (int x = 0; x < 40; ++x) {
        const PixelStreams pixel = sampler.Streams(PixelStream(3, x, y));
        const Ray ray = scene.camera().GenerateRay(sampler.Sample(x, y, 0, pixel));
        PixelCounts counts_a, counts_b;
        const Rgb a = integrator.Li(ray, {}, pixel.Child(streams::kPath), counts_a);
        const Rgb b = integrator.Li(ray, {}, RandomStream(), counts_b);
        differing += std::memcmp(&a, &b, sizeof(Rgb)) != 0;
        lit += Luminance(a) > 0;
        if (!soft_shadows) {
          EXPECT_EQ(counts_a.rays.total(), counts_b.rays.total());
        }
      }
    EXPECT_GT(lit, 600);
    if (soft_shadows)
      EXPECT_GT(differing, 10) << "sampled shadows draw from the path stream";
    else
      EXPECT_EQ(differing, 0) << "something draws random numbers with shadows and glossy off";
  }
}

}  // namespace
}  // namespace adaptrace
