// Textures (scene/texture_loading.h, render/textures.h): decoding and sRGB, mip-maps, the
// filtered lookups (a footprint's average, no aliasing), UV transforms and wrap modes, and
// textures in JSON scene files.

#include <adaptrace/render/renderer.h>
#include <adaptrace/render/scene.h>
#include <adaptrace/render/textures.h>
#include <adaptrace/scene/scene_file.h>
#include <adaptrace/scene/texture_loading.h>
#include <adaptrace/util/errors.h>
#include <adaptrace/util/image_io.h>
#include <adaptrace/util/random.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "test_support.h"

namespace adaptrace {
namespace {

namespace fs = std::filesystem;
using testing::ScratchDir;

std::string ErrorOf(const std::function<void()>& action) {
  try {
    action();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

Rgb Mean(const MipLevel& level) {
  Rgb sum(0.0f);
  for (const Rgb& t : level.texels) sum += t;
  return sum / static_cast<float>(level.texels.size());
}

TEST(TextureDecode, PngIsDecodedFromSrgbOrReadLinear) {
  ScratchDir dir;
  Image image(2, 1);
  image.at(0, 0) = Rgb(0.5f, 0.25f, 1.0f);
  image.at(1, 0) = Rgb(0.0f);
  const fs::path png = dir.path() / "t.png";
  WritePng(png, image);
  const Texture srgb = LoadTextureFile(png, TextureEncoding::kSrgb);
  ASSERT_EQ(srgb.levels[0].width, 2);
  const Rgb decoded = srgb.levels[0].texels[0];
  // 8-bit sRGB codes round: within half a code's step of the linear value.
  EXPECT_NEAR(decoded.x, 0.5f, 0.004f);
  EXPECT_NEAR(decoded.y, 0.25f, 0.004f);
  EXPECT_NEAR(decoded.z, 1.0f, 1e-6f);
  EXPECT_NEAR(decoded.x, SrgbToLinear(float(ToSrgb8(0.5f)) / 255), 1e-6f);
  const Texture linear = LoadTextureFile(png, TextureEncoding::kLinear);
  // Code 188 (sRGB of 0.5) read as data.
  EXPECT_NEAR(linear.levels[0].texels[0].x, float(ToSrgb8(0.5f)) / 255, 1e-6f);
}

TEST(TextureDecode, ExrKeepsItsFloats) {
  ScratchDir dir;
  Image image(1, 1);
  image.at(0, 0) = Rgb(12.5f, 0.125f, 3.0f);  // HDR: above 1
  const fs::path exr = dir.path() / "t.exr";
  WriteExr(exr, image);
  const Texture t = LoadTextureFile(exr, TextureEncoding::kSrgb);
  EXPECT_EQ(t.levels[0].texels[0], Rgb(12.5f, 0.125f, 3.0f));
}

TEST(TextureDecode, BadFilesAreNamed) {
  ScratchDir dir;
  const fs::path missing = dir.path() / "none.png";
  std::string m = ErrorOf([&] { LoadTextureFile(missing, TextureEncoding::kSrgb); });
  EXPECT_NE(m.find(missing.string()), std::string::npos) << m;
  EXPECT_NE(m.find("no such texture file"), std::string::npos) << m;
  const fs::path corrupt = dir.Write("bad.png", "\x89PNG but not really");
  m = ErrorOf([&] { LoadTextureFile(corrupt, TextureEncoding::kSrgb); });
  EXPECT_NE(m.find("cannot decode the image"), std::string::npos) << m;
  const fs::path empty = dir.Write("empty.jpg", "");
  m = ErrorOf([&] { LoadTextureFile(empty, TextureEncoding::kSrgb); });
  EXPECT_NE(m.find("empty"), std::string::npos) << m;
}

TEST(MipMaps, EveryLevelKeepsTheMeanDownToOneTexel) {
  std::vector<Rgb> texels;
  const RandomStream random(7);
  for (int i = 0; i < 13 * 7; ++i) texels.push_back(Rgb(random.Uniform2D(i).x));  // odd sizes
  const Texture t = MakeImageTexture(13, 7, texels, "random");
  ASSERT_EQ(t.levels.back().width, 1);
  ASSERT_EQ(t.levels.back().height, 1);
  const Rgb mean = Mean(t.levels[0]);
  for (const MipLevel& level : t.levels) EXPECT_NEAR(Mean(level).x, mean.x, 1e-5f);
}

TEST(CheckerFilter, SmallFootprintsArePointSamplesLargeOnesTheMean) {
  const Texture checker = MakeCheckerTexture(4, Rgb(0.0f), Rgb(1.0f));
  // Squares of side 1/4: (0.1, 0.1) is in square (0, 0) (even), (0.3, 0.1) in (1, 0).
  EXPECT_EQ(LookupTexture(checker, 0.1f, 0.1f, 0), Rgb(0.0f));
  EXPECT_EQ(LookupTexture(checker, 0.3f, 0.1f, 0), Rgb(1.0f));
  EXPECT_EQ(LookupTexture(checker, 0.1f, 0.1f, 0.01f), Rgb(0.0f));  // inside the square
  // The average over a footprint converges to the mean colour as it grows: along each axis
  // at most one square's worth is unbalanced, a fraction 1 / (2 w) of w squares, and the two
  // axes' imbalances multiply (odd = 1/2 - 2 (a - 1/2)(b - 1/2)).
  for (float width : {0.3f, 1.3f, 5.3f, 21.3f, 85.3f}) {
    const float squares = width * 4;
    const float error = std::abs(LookupTexture(checker, 0.37f, 0.61f, width).x - 0.5f);
    EXPECT_LE(error, 0.5f / (squares * squares) + 1e-5f) << width;
  }
  EXPECT_LT(std::abs(LookupTexture(checker, 0.37f, 0.61f, 85.3f).x - 0.5f), 1e-4f);
}

// The closed form equals a brute-force average of point samples over the footprint.
TEST(CheckerFilter, EqualsTheBoxAverageOfPointSamples) {
  const Texture checker = MakeCheckerTexture(3, Rgb(0.2f, 0.0f, 1.0f), Rgb(0.8f, 1.0f, 0.0f));
  const RandomStream random(11);
  for (int trial = 0; trial < 20; ++trial) {
    const Vec2 centre = random.Uniform2D(static_cast<uint64_t>(trial));
    const float width = 0.05f + random.Uniform2D(100 + trial).x;
    constexpr int kN = 400;
    Rgb sum(0.0f);
    for (int i = 0; i < kN; ++i)
      for (int j = 0; j < kN; ++j)
        sum += LookupTexture(checker, centre.x + width * ((i + 0.5f) / kN - 0.5f),
                             centre.y + width * ((j + 0.5f) / kN - 0.5f), 0);
    const Rgb expected = sum / float(kN * kN);
    const Rgb filtered = LookupTexture(checker, centre.x, centre.y, width);
    EXPECT_NEAR(filtered.x, expected.x, 0.01f) << trial;
    EXPECT_NEAR(filtered.y, expected.y, 0.01f) << trial;
  }
}

TEST(ImageFilter, FootprintsBeyondTheTexelsGiveTheMean) {
  // A 64 x 64 one-texel checker: point samples alternate, a footprint of many texels does not.
  std::vector<Rgb> texels;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) texels.push_back(Rgb(float((x + y) % 2)));
  const Texture t = MakeImageTexture(64, 64, texels, "fine checker");
  EXPECT_EQ(LookupTexture(t, 0.5f / 64, 0.5f / 64, 0), Rgb(0.0f));
  EXPECT_EQ(LookupTexture(t, 1.5f / 64, 0.5f / 64, 0), Rgb(1.0f));
  const RandomStream random(3);
  for (int i = 0; i < 50; ++i) {
    const Vec2 uv = random.Uniform2D(static_cast<uint64_t>(i));
    EXPECT_NEAR(LookupTexture(t, uv.x, uv.y, 8.0f / 64).x, 0.5f, 1e-5f);
  }
}

TEST(ImageFilter, WrapModesAndTransform) {
  const Texture base = MakeImageTexture(2, 1, {Rgb(0.0f), Rgb(1.0f)}, "two");
  Texture t = base;
  // Texel centres at u = 0.25 and 0.75; repeat wraps 1.25 to 0.25.
  EXPECT_EQ(LookupTexture(t, 1.25f, 0.5f, 0), Rgb(0.0f));
  t.wrap = {Texture::Wrap::kClamp, Texture::Wrap::kClamp};
  EXPECT_EQ(LookupTexture(t, 1.75f, 0.5f, 0), Rgb(1.0f));
  t.wrap = {Texture::Wrap::kMirror, Texture::Wrap::kRepeat};
  EXPECT_EQ(LookupTexture(t, 1.25f, 0.5f, 0), Rgb(1.0f));  // mirrored: 1.25 -> 0.75
  t = base;
  t.transform.offset = {0.5f, 0};  // u + 0.5
  EXPECT_EQ(LookupTexture(t, 0.25f, 0.5f, 0), Rgb(1.0f));
  t.transform = {};
  t.transform.scale = {2, 1};  // 2u
  EXPECT_EQ(LookupTexture(t, 0.375f, 0.5f, 0), Rgb(1.0f));
}

// A checker floor seen at a grazing angle with one ray per pixel: with the footprint filter
// the far rows average to the mean colour instead of aliasing into noise or moire.
TEST(TexturedRender, FarCheckerDoesNotAliasUnderOneRayPerPixel) {
  SceneDescription scene = testing::EmptyScene(64, 48);
  scene.camera.eye = {0, 1, 0};
  scene.camera.target = {0, 0.8f, -10};
  scene.ambient = Rgb(1.0f);
  scene.textures.push_back(MakeCheckerTexture(400, Rgb(0.0f), Rgb(1.0f)));
  Material floor;
  floor.name = "floor";
  floor.diffuse = Rgb(1.0f);
  floor.textures.diffuse = 0;
  scene.materials = {floor};
  scene.quads.push_back({{-100, 0, 10}, {200, 0, 0}, {0, 0, -200}, 0});
  const Scene built(scene);
  const RenderResult result = testing::RenderWith(built, RenderSettings{}, 1);
  // Rows near the horizon: texture far smaller than a pixel there.
  double sum = 0, squares = 0;
  int n = 0;
  for (int y = 26; y < 30; ++y)
    for (int x = 0; x < 64; ++x) {
      const float v = result.film.ToImage().at(x, y).x;
      sum += v, squares += double(v) * v, ++n;
    }
  const double mean = sum / n, variance = squares / n - mean * mean;
  EXPECT_NEAR(mean, 0.5, 0.05);
  EXPECT_LT(variance, 0.002);  // unfiltered point samples give about 0.25
}

TEST(JsonTextures, ColoursTakeTexturesAndCheckers) {
  ScratchDir dir;
  Image image(1, 1);
  image.at(0, 0) = Rgb(0.5f);
  WritePng(dir.path() / "wood.png", image);
  const SceneDescription scene = LoadSceneFile(dir.Write("s.json", R"({
    "materials": {
      "wood": {"diffuse": {"texture": "wood.png", "factor": [1, 0.5, 0.5]}},
      "tiles": {"diffuse": {"checker": {"scale": 4, "colours": [0.1, [0.9, 0.8, 0.7]]}},
                "emission": {"checker": {}}}
    },
    "objects": [{"type": "quad", "corner": [0, 0, 0], "edge_u": [1, 0, 0], "edge_v": [0, 1, 0],
                 "material": "wood"}]})"));
  ASSERT_EQ(scene.textures.size(), 3u);
  EXPECT_EQ(scene.materials[0].textures.diffuse, 0);
  EXPECT_EQ(scene.materials[0].diffuse, Rgb(1, 0.5f, 0.5f));
  EXPECT_EQ(scene.textures[1].kind, Texture::Kind::kChecker);
  EXPECT_EQ(scene.textures[1].checker_scale, 4);
  EXPECT_EQ(scene.textures[1].checker_colours[1], Rgb(0.9f, 0.8f, 0.7f));
  EXPECT_EQ(scene.materials[1].textures.emission, 2);
}

TEST(JsonTextures, ErrorsAreLocated) {
  ScratchDir dir;
  const auto error = [&](const std::string& material) {
    const fs::path json = dir.Write("bad.json", "{\"materials\": {\"m\":\n" + material + "\n}}");
    return ErrorOf([&] { LoadSceneFile(json); });
  };
  std::string m = error(R"({"diffuse": {"texture": "missing.png"}})");
  EXPECT_NE(m.find("bad.json:2:"), std::string::npos) << m;
  EXPECT_NE(m.find("cannot load texture \"missing.png\": no such texture file"), std::string::npos)
      << m;
  m = error(R"({"diffuse": {"checker": {"scale": 0}}})");
  EXPECT_NE(m.find("\"scale\" must be > 0"), std::string::npos) << m;
  m = error(R"({"diffuse": {"checker": {"size": 2}}})");
  EXPECT_NE(m.find("\"size\""), std::string::npos) << m;
  m = error(R"({"diffuse": {"factor": 2}})");
  EXPECT_NE(m.find("exactly one of \"texture\""), std::string::npos) << m;
}

}  // namespace
}  // namespace adaptrace
