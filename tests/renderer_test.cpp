#include <adaptrace/builtin_scenes.h>
#include <adaptrace/renderer.h>
#include <gtest/gtest.h>

#include <cstring>

namespace adaptrace {
namespace {

SceneDescription SmallDefaultScene() {
  SceneDescription scene = MakeBuiltinScene("default");
  scene.image = {96, 72};
  return scene;
}

bool SameBits(const Film& a, const Film& b) {
  if (a.width() != b.width() || a.height() != b.height()) return false;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x)
      if (std::memcmp(&a.colour(x, y), &b.colour(x, y), sizeof(Rgb)) != 0) return false;
  return true;
}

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

}  // namespace
}  // namespace adaptrace
