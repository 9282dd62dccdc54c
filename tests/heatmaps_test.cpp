// Heatmaps (heatmaps.h) against hand-built films with known counts and against a render
// whose counts follow from its geometry: the heat of an effect, the colours of the plain
// and overlay maps after the sRGB display transform, the combined map's palette and what
// counts as "extra rays".

#include <adaptrace/render/renderer.h>
#include <adaptrace/report/heatmaps.h>
#include <adaptrace/util/image_io.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <string>
#include <vector>

#include "test_support.h"

namespace adaptrace {
namespace {

constexpr std::array<bool, kEffectCount> kTrackAll = {true, true, true, true, true};

// Counts of one effect at a pixel: `points` points, `rays` rays, `refined` of them refined.
PixelCounts EffectCounts(Effect e, uint32_t points, uint32_t rays, uint32_t refined = 0) {
  PixelCounts counts;
  auto& c = counts.effect(e);
  c.points = points, c.rays = rays, c.refined = refined;
  c.max_rays_per_point = points ? rays : 0;
  return counts;
}

// What the display shows for a heatmap pixel: the sRGB encoding of its linear value.
Rgb Displayed(const Rgb& linear) {
  return {LinearToSrgb(linear.x), LinearToSrgb(linear.y), LinearToSrgb(linear.z)};
}

void ExpectDisplayed(const Image& image, int x, int y, const Rgb& expected,
                     const std::string& what) {
  const Rgb shown = Displayed(image.at(x, y));
  EXPECT_NEAR(shown.x, expected.x, 1e-5f) << what << " red at " << x << "," << y;
  EXPECT_NEAR(shown.y, expected.y, 1e-5f) << what << " green at " << x << "," << y;
  EXPECT_NEAR(shown.z, expected.z, 1e-5f) << what << " blue at " << x << "," << y;
}

TEST(EffectColour, FollowsTheDocumentedPalette) {
  EXPECT_EQ(EffectColour(Effect::kAa), Rgb(1, 0, 0));       // red
  EXPECT_EQ(EffectColour(Effect::kShadows), Rgb(0, 1, 0));  // green
  EXPECT_EQ(EffectColour(Effect::kGlossy), Rgb(1, 1, 0));   // yellow
  EXPECT_EQ(EffectColour(Effect::kMotion), Rgb(0, 1, 1));   // cyan
  EXPECT_EQ(EffectColour(Effect::kDof), Rgb(1, 0.5f, 0));   // orange
}

// ----------------------------------------------------------------------------------------
// EffectHeat = (rays / points) / configured rays, clamped to 1; 0 without points or when
// the film does not track the effect.

TEST(EffectHeat, IsMeanRaysPerPointOverTheConfiguredCountClampedToOne) {
  Film film(6, 1, kTrackAll);
  film.Set(0, 0, Rgb(0.0f), EffectCounts(Effect::kShadows, 1, 4));      // 4 / 16
  film.Set(1, 0, Rgb(0.0f), EffectCounts(Effect::kShadows, 3, 24));     // 8 / 16
  film.Set(2, 0, Rgb(0.0f), EffectCounts(Effect::kShadows, 2, 32, 2));  // 16 / 16
  film.Set(3, 0, Rgb(0.0f), EffectCounts(Effect::kShadows, 1, 20, 1));  // 20 / 16 -> 1
  film.Set(4, 0, Rgb(0.0f), EffectCounts(Effect::kShadows, 0, 0));      // no points
  film.Set(5, 0, Rgb(0.0f), EffectCounts(Effect::kShadows, 4, 5));      // 1.25 / 16
  const EffectSettings shadows{Method::kFpm, 16};
  const float expected[] = {0.25f, 0.5f, 1.0f, 1.0f, 0.0f, 1.25f / 16};
  for (int x = 0; x < 6; ++x)
    EXPECT_FLOAT_EQ(EffectHeat(film, Effect::kShadows, shadows, x, 0), expected[x]) << x;
  // The scale is the configured count: the same pixel at N = 4 saturates.
  EXPECT_FLOAT_EQ(EffectHeat(film, Effect::kShadows, {Method::kFpm, 4}, 0, 0), 1.0f);
  EXPECT_FLOAT_EQ(EffectHeat(film, Effect::kShadows, {Method::kUniform, 64}, 1, 0), 0.125f);
  // Other effects have no points there.
  for (Effect e : {Effect::kAa, Effect::kGlossy, Effect::kMotion, Effect::kDof})
    EXPECT_EQ(EffectHeat(film, e, {Method::kUniform, 16}, 1, 0), 0.0f) << EffectName(e);
}

TEST(EffectHeat, IsZeroWhereTheEffectIsNotTracked) {
  std::array<bool, kEffectCount> tracked{};
  tracked[static_cast<int>(Effect::kAa)] = true;
  Film film(1, 1, tracked);
  PixelCounts counts = EffectCounts(Effect::kAa, 1, 8);
  counts.effect(Effect::kGlossy) = EffectCounts(Effect::kGlossy, 2, 16).effect(Effect::kGlossy);
  film.Set(0, 0, Rgb(0.5f), counts);
  EXPECT_FLOAT_EQ(EffectHeat(film, Effect::kAa, {Method::kUniform, 16}, 0, 0), 0.5f);
  EXPECT_FALSE(film.tracks(Effect::kGlossy));
  EXPECT_EQ(EffectHeat(film, Effect::kGlossy, {Method::kAdaptive, 16}, 0, 0), 0.0f);
  EXPECT_FALSE(SpentExtraRays(film, Effect::kGlossy, {Method::kUniform, 16}, 0, 0));
  // The map of an untracked effect is black.
  const Image map = EffectHeatmap(film, Effect::kGlossy, {Method::kAdaptive, 16});
  EXPECT_EQ(map.at(0, 0), Rgb(0.0f));
}

// From a render: a floor under a quad light with a large occluder, seen from above (24 x 24,
// one camera ray per pixel). With FPM at N = 16 every floor point is one shadow point:
// fully lit (columns 0..7) and umbra (16..23) points shoot the 4 corner rays, heat 4/16;
// penumbra points (8..15) 4 + 16, heat 1. Antialiasing is off: not tracked, heat 0.
SceneDescription PenumbraFloorScene() {
  SceneDescription d = testing::EmptyScene(24, 24);
  d.camera = {
      .eye = {0, 1.5f, 0}, .target = {0, 0, 0}, .up = {0, 0, -1}, .vertical_fov_degrees = 90};
  d.materials = {Material{.name = "floor", .diffuse = Rgb(0.8f)}};
  d.quads.push_back({{-20, 0, -25}, {0, 0, 40}, {40, 0, 0}, 0});  // floor, diagonal out of view
  d.quads.push_back({{0, 2, -20}, {0, 0, 40}, {20, 0, 0}, 0});    // occluder over x >= 0
  d.quad_lights.push_back({{-0.5f, 4, -0.5f}, {1, 0, 0}, {0, 0, 1}, Rgb(5.0f)});
  return d;
}

RenderResult RenderShadows(const Scene& scene, const EffectSettings& shadows) {
  RenderOptions options;
  options.settings.shadows = shadows;
  options.threads = 1;
  options.seed = 3;
  return Render(scene, options);
}

TEST(EffectHeat, FromARenderFollowsTheCornerTest) {
  const Scene scene(PenumbraFloorScene());
  const EffectSettings fpm{Method::kFpm, 16, 0.01f};
  const RenderResult r = RenderShadows(scene, fpm);
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 24; ++x) {
      const bool penumbra = x >= 8 && x <= 15;
      EXPECT_FLOAT_EQ(EffectHeat(r.film, Effect::kShadows, fpm, x, y), penumbra ? 1.0f : 0.25f)
          << x << "," << y;
      EXPECT_EQ(SpentExtraRays(r.film, Effect::kShadows, fpm, x, y), penumbra) << x << "," << y;
      EXPECT_EQ(EffectHeat(r.film, Effect::kAa, {Method::kUniform, 16}, x, y), 0.0f);
    }
  // Uniform: N rays at every point, heat 1 everywhere; at N = 1 one ray per point is not
  // "extra".
  const RenderResult uniform = RenderShadows(scene, {Method::kUniform, 16});
  const RenderResult single = RenderShadows(scene, {Method::kUniform, 1});
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 24; ++x) {
      EXPECT_FLOAT_EQ(EffectHeat(uniform.film, Effect::kShadows, {Method::kUniform, 16}, x, y),
                      1.0f);
      EXPECT_TRUE(SpentExtraRays(uniform.film, Effect::kShadows, {Method::kUniform, 16}, x, y));
      EXPECT_FALSE(SpentExtraRays(single.film, Effect::kShadows, {Method::kUniform, 1}, x, y));
    }
}

// ----------------------------------------------------------------------------------------
// The plain map: black to the effect's colour, in display values.

class EffectHeatmapColours : public ::testing::TestWithParam<Effect> {};

TEST_P(EffectHeatmapColours, RunFromBlackToTheEffectColourOnTheDisplay) {
  const Effect e = GetParam();
  const EffectSettings settings{Method::kUniform, 8};
  Film film(5, 1, kTrackAll);
  const uint32_t rays[] = {0, 2, 4, 8, 80};  // heat 0 (no points), 1/4, 1/2, 1, 1 (clamped)
  for (int x = 0; x < 5; ++x) film.Set(x, 0, Rgb(0.7f), EffectCounts(e, x == 0 ? 0 : 1, rays[x]));
  const Image map = EffectHeatmap(film, e, settings);
  ASSERT_EQ(map.width, 5);
  ASSERT_EQ(map.height, 1);
  const Rgb colour = EffectColour(e);
  const float heat[] = {0, 0.25f, 0.5f, 1, 1};
  for (int x = 0; x < 5; ++x)
    ExpectDisplayed(map, x, 0, colour * heat[x], std::string(EffectName(e)));
  EXPECT_EQ(map.at(0, 0), Rgb(0.0f)) << "no rays: black";
  // Full heat is the effect colour decoded to linear (sRGB 0 and 1 are linear 0 and 1).
  EXPECT_NEAR(map.at(3, 0).x, SrgbToLinear(colour.x), 1e-6f);
  EXPECT_NEAR(map.at(3, 0).y, SrgbToLinear(colour.y), 1e-6f);
  EXPECT_NEAR(map.at(3, 0).z, SrgbToLinear(colour.z), 1e-6f);
  // Half heat is half the display value, not half the linear value.
  if (colour.x == 1) {
    EXPECT_LT(map.at(2, 0).x, 0.3f);
  }

  // The overlay blends the dimmed grey render into the colour by the heat.
  const Image overlay = EffectHeatmapOverlay(film, e, settings);
  const float grey = 0.6f * LinearToSrgb(Luminance(Rgb(0.7f)));
  for (int x = 0; x < 5; ++x)
    ExpectDisplayed(overlay, x, 0, Lerp(heat[x], Rgb(grey), colour),
                    fmt::format("{} overlay", EffectName(e)));
}

INSTANTIATE_TEST_SUITE_P(Effects, EffectHeatmapColours, ::testing::ValuesIn(kAllEffects),
                         [](const auto& info) { return std::string(EffectName(info.param)); });

// ----------------------------------------------------------------------------------------
// SpentExtraRays: an adaptive method's test asked for more at some point of the pixel; a
// uniform method shot more than one ray per point.

TEST(SpentExtraRays, AdaptiveMethodsCountRefinedPointsUniformOnesMoreThanOneRayPerPoint) {
  Film film(5, 1, kTrackAll);
  film.Set(0, 0, Rgb(0.0f), EffectCounts(Effect::kAa, 1, 5, 0));   // FUM test only
  film.Set(1, 0, Rgb(0.0f), EffectCounts(Effect::kAa, 1, 17, 1));  // FUM refined
  film.Set(2, 0, Rgb(0.0f), EffectCounts(Effect::kAa, 1, 1, 0));   // one ray
  film.Set(3, 0, Rgb(0.0f), EffectCounts(Effect::kAa, 0, 0, 0));   // nothing
  film.Set(4, 0, Rgb(0.0f), EffectCounts(Effect::kAa, 3, 3, 1));   // refined, 1 ray a point
  for (Method adaptive : {Method::kFum, Method::kTum, Method::kSqm}) {
    const EffectSettings s{adaptive, 16};
    EXPECT_FALSE(SpentExtraRays(film, Effect::kAa, s, 0, 0)) << "test rays are not extra";
    EXPECT_TRUE(SpentExtraRays(film, Effect::kAa, s, 1, 0));
    EXPECT_FALSE(SpentExtraRays(film, Effect::kAa, s, 2, 0));
    EXPECT_FALSE(SpentExtraRays(film, Effect::kAa, s, 3, 0));
    EXPECT_TRUE(SpentExtraRays(film, Effect::kAa, s, 4, 0));
  }
  for (Method uniform : {Method::kUniform, Method::kStratified}) {
    const EffectSettings s{uniform, 16};
    EXPECT_TRUE(SpentExtraRays(film, Effect::kAa, s, 0, 0));
    EXPECT_TRUE(SpentExtraRays(film, Effect::kAa, s, 1, 0));
    EXPECT_FALSE(SpentExtraRays(film, Effect::kAa, s, 2, 0)) << "one ray per point";
    EXPECT_FALSE(SpentExtraRays(film, Effect::kAa, s, 3, 0));
    EXPECT_FALSE(SpentExtraRays(film, Effect::kAa, s, 4, 0));
  }
}

// ----------------------------------------------------------------------------------------
// The combined map: one effect = its colour; aa + glossy = blue; any other pair = magenta;
// three or more = white; none = the dimmed grey render.

TEST(CombinedHeatmap, UsesTheDocumentedPalette) {
  RenderSettings settings;
  settings.aa = {Method::kFum, 16};
  settings.shadows = {Method::kUniform, 16};
  settings.glossy = {Method::kAdaptive, 16};
  settings.motion = {Method::kUniform, 8};
  settings.dof = {Method::kUniform, 8};

  // Per pixel: which effects spend extra rays there.
  const auto aa = [](PixelCounts& c, bool extra) {
    c.effect(Effect::kAa) = EffectCounts(Effect::kAa, 1, extra ? 17 : 5, extra).effect(Effect::kAa);
  };
  const auto shadows = [](PixelCounts& c) {
    c.effect(Effect::kShadows) = EffectCounts(Effect::kShadows, 2, 32).effect(Effect::kShadows);
  };
  const auto glossy = [](PixelCounts& c, bool extra) {
    c.effect(Effect::kGlossy) =
        EffectCounts(Effect::kGlossy, 1, extra ? 16 : 4, extra).effect(Effect::kGlossy);
  };
  const auto motion = [](PixelCounts& c) {
    c.effect(Effect::kMotion) = EffectCounts(Effect::kMotion, 1, 8).effect(Effect::kMotion);
  };
  const auto dof = [](PixelCounts& c) {
    c.effect(Effect::kDof) = EffectCounts(Effect::kDof, 1, 8).effect(Effect::kDof);
  };
  struct Case {
    std::string name;
    std::function<void(PixelCounts&)> fill;
    Rgb colour;  // display colour; negative = the grey render
  };
  const Rgb kGrey(-1.0f);
  const std::vector<Case> cases = {
      {"none", [](PixelCounts&) {}, kGrey},
      {"only test rays", [&](PixelCounts& c) { aa(c, false), glossy(c, false); }, kGrey},
      {"aa", [&](PixelCounts& c) { aa(c, true); }, {1, 0, 0}},
      {"shadows", [&](PixelCounts& c) { shadows(c); }, {0, 1, 0}},
      {"glossy", [&](PixelCounts& c) { glossy(c, true); }, {1, 1, 0}},
      {"motion", [&](PixelCounts& c) { motion(c); }, {0, 1, 1}},
      {"dof", [&](PixelCounts& c) { dof(c); }, {1, 0.5f, 0}},
      {"aa + glossy", [&](PixelCounts& c) { aa(c, true), glossy(c, true); }, {0, 0, 1}},
      {"aa + glossy, aa test only",
       [&](PixelCounts& c) { aa(c, false), glossy(c, true); },
       {1, 1, 0}},
      {"aa + shadows", [&](PixelCounts& c) { aa(c, true), shadows(c); }, {1, 0, 1}},
      {"shadows + glossy", [&](PixelCounts& c) { shadows(c), glossy(c, true); }, {1, 0, 1}},
      {"motion + dof", [&](PixelCounts& c) { motion(c), dof(c); }, {1, 0, 1}},
      {"aa + shadows + glossy",
       [&](PixelCounts& c) { aa(c, true), shadows(c), glossy(c, true); },
       {1, 1, 1}},
      {"all five",
       [&](PixelCounts& c) { aa(c, true), shadows(c), glossy(c, true), motion(c), dof(c); },
       {1, 1, 1}},
  };
  const int n = static_cast<int>(cases.size());
  Film film(n, 1, kTrackAll);
  for (int x = 0; x < n; ++x) {
    PixelCounts counts;
    cases[x].fill(counts);
    film.Set(x, 0, Rgb(0.1f * static_cast<float>(x % 5), 0.3f, 0.5f), counts);
  }
  const Image map = CombinedHeatmap(film, settings);
  for (int x = 0; x < n; ++x) {
    Rgb expected = cases[x].colour;
    if (expected.x < 0)
      expected = Rgb(0.6f * LinearToSrgb(std::clamp(Luminance(film.colour(x, 0)), 0.0f, 1.0f)));
    ExpectDisplayed(map, x, 0, expected, cases[x].name);
  }
}

// A render's combined map: the corner test's penumbra is green, the rest grey.
TEST(CombinedHeatmap, FromARenderMarksThePenumbra) {
  const Scene scene(PenumbraFloorScene());
  RenderSettings settings;
  settings.shadows = {Method::kTpm, 16, 0.01f};
  RenderOptions options;
  options.settings = settings;
  options.threads = 1;
  const RenderResult r = Render(scene, options);
  const Image map = CombinedHeatmap(r.film, settings);
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 24; ++x) {
      const bool penumbra = x >= 8 && x <= 15;
      const Rgb grey(0.6f * LinearToSrgb(std::clamp(Luminance(r.film.colour(x, y)), 0.0f, 1.0f)));
      ExpectDisplayed(map, x, y, penumbra ? Rgb(0, 1, 0) : grey, "tpm");
    }
}

// ----------------------------------------------------------------------------------------
// Readable maps (render --heatmap): the counts' own range on a linear or log scale, a
// monotone colour ramp, and a legend strip with the counts.

TEST(HeatRange, AutoPicksLogWhenTheCountsSpanTenTimesOrMore) {
  EXPECT_TRUE(ChooseHeatRange(HeatmapScale::kAuto, 4, 68).log);
  EXPECT_TRUE(ChooseHeatRange(HeatmapScale::kAuto, 5, 50).log);
  EXPECT_FALSE(ChooseHeatRange(HeatmapScale::kAuto, 5, 49).log);
  EXPECT_FALSE(ChooseHeatRange(HeatmapScale::kAuto, 16, 24).log);
  EXPECT_FALSE(ChooseHeatRange(HeatmapScale::kLinear, 1, 1000).log);
  EXPECT_TRUE(ChooseHeatRange(HeatmapScale::kLog, 16, 24).log);
  // One value everywhere: nothing to scale, everything at the top.
  const HeatRange flat = ChooseHeatRange(HeatmapScale::kLog, 16, 16);
  EXPECT_FALSE(flat.log);
  EXPECT_EQ(flat(16), 1.0f);
  EXPECT_EQ(ParseHeatmapScale("log"), HeatmapScale::kLog);
  EXPECT_EQ(ParseHeatmapScale("auto"), HeatmapScale::kAuto);
  EXPECT_EQ(ParseHeatmapScale("linear"), HeatmapScale::kLinear);
  EXPECT_EQ(ParseHeatmapScale("loud"), std::nullopt);
  EXPECT_EQ(HeatmapScaleName(HeatmapScale::kLog), "log");
}

TEST(HeatRange, MapsTheEndsToZeroAndOneAndInverts) {
  const HeatRange linear{false, 4, 68}, log{true, 4, 64};
  EXPECT_FLOAT_EQ(linear(4), 0);
  EXPECT_FLOAT_EQ(linear(36), 0.5f);
  EXPECT_FLOAT_EQ(linear(68), 1);
  EXPECT_FLOAT_EQ(linear(100), 1) << "clamped";
  EXPECT_FLOAT_EQ(log(4), 0);
  EXPECT_FLOAT_EQ(log(16), 0.5f) << "the geometric middle";
  EXPECT_FLOAT_EQ(log(64), 1);
  EXPECT_NEAR(log.CountAt(0.5f), 16, 1e-4);
  EXPECT_NEAR(linear.CountAt(0.25f), 20, 1e-4);
  EXPECT_EQ(log.Describe(), "log scale, 4 to 64");
  EXPECT_EQ(HeatRange({false, 16, 16}).Describe(), "16 everywhere");
}

TEST(HeatRamp, LuminanceGrowsWithTheHeatForEveryEffectColour) {
  for (Effect e : kAllEffects) {
    float previous = -1;
    for (int i = 0; i <= 100; ++i) {
      const float luminance = Luminance(HeatRamp(EffectColour(e), i / 100.0f));
      EXPECT_GT(luminance, previous) << EffectName(e) << " at " << i;
      previous = luminance;
    }
    // The fewest rays are a dark shade, not black: black means no points.
    EXPECT_GT(Luminance(HeatRamp(EffectColour(e), 0)), 0.01f) << EffectName(e);
  }
}

TEST(FormatCount, IsShortAndRound) {
  EXPECT_EQ(FormatCount(4), "4");
  EXPECT_EQ(FormatCount(5.4), "5.4");
  EXPECT_EQ(FormatCount(340), "340");
  EXPECT_EQ(FormatCount(1757), "1757");
  EXPECT_EQ(FormatCount(12345), "12.3k");
  EXPECT_EQ(FormatCount(1.5e6), "1.5M");
}

TEST(DigitFont, DrawsTheGlyphCellsAndNothingElse) {
  Image image(8, 7);
  DrawText(image, 1, 1, "1", 1, Rgb(1.0f));
  const char* expected[] = {"........", "..#.....", ".##.....", "..#.....",
                            "..#.....", ".###....", "........"};
  for (int y = 0; y < 7; ++y)
    for (int x = 0; x < 8; ++x)
      EXPECT_EQ(image.at(x, y).x == 1.0f, expected[y][x] == '#') << x << "," << y;
  EXPECT_EQ(TextWidth("10", 1), 7);
  EXPECT_EQ(TextWidth("10", 3), 21);
  EXPECT_EQ(TextWidth("1.5M", 1), 3 + 1 + 1 + 1 + 3 + 1 + 5);
  // Every digit has ink, and no two digits look the same.
  std::vector<std::vector<bool>> seen;
  for (char c = '0'; c <= '9'; ++c) {
    Image digit(3, 5);
    DrawText(digit, 0, 0, std::string(1, c), 1, Rgb(1.0f));
    std::vector<bool> cells;
    for (const Rgb& p : digit.pixels) cells.push_back(p.x == 1.0f);
    EXPECT_NE(std::count(cells.begin(), cells.end(), true), 0) << c;
    EXPECT_EQ(std::find(seen.begin(), seen.end(), cells), seen.end()) << c;
    seen.push_back(cells);
  }
}

// A film whose shadow points average 5 to 68 rays (most at 5, as an adaptive method's),
// with a row of pixels without points.
Film SpreadShadowFilm(int width, int height) {
  Film film(width, height, kTrackAll);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const uint32_t rays = y == 0 ? 0 : (x == width - 1 ? 68 : 5 + (x % 4 == 0 ? x : 0));
      film.Set(x, y, Rgb(0.4f), EffectCounts(Effect::kShadows, rays ? 1 : 0, rays));
    }
  return film;
}

TEST(ReadableHeatmap, ColoursFollowTheCountsOwnRangeWithALegendBelow) {
  const int width = 64, height = 10;
  const Film film = SpreadShadowFilm(width, height);
  const ReadableHeatmap map =
      ReadableEffectHeatmap(film, Effect::kShadows, HeatmapScale::kAuto, false);
  EXPECT_TRUE(map.range.log) << "5 to 68 spans more than 10x";
  EXPECT_EQ(map.range.low, 5);
  EXPECT_EQ(map.range.high, 68);
  ASSERT_EQ(map.image.width, width);
  ASSERT_EQ(map.image.height, height + LegendHeight(width));
  const Rgb green = EffectColour(Effect::kShadows);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const auto& c = film.effect(Effect::kShadows, x, y);
      const Rgb expected =
          c.points ? HeatRamp(green, map.range(static_cast<double>(c.rays))) : Rgb(0.0f);
      ExpectDisplayed(map.image, x, y, expected, "shadows");
    }
  // The most rays reach the top of the ramp, not 68 / 256 of it.
  ExpectDisplayed(map.image, width - 1, 1, HeatRamp(green, 1), "max");
  // The legend: a bar from the ramp's bottom to its top, and white digits under it.
  const int cell = LegendCell(width), bar = height + 2 * cell;
  ExpectDisplayed(map.image, 2 * cell, bar, HeatRamp(green, 0), "bar start");
  ExpectDisplayed(map.image, width - 2 * cell - 1, bar, HeatRamp(green, 1), "bar end");
  int ink = 0;
  for (int y = bar + 6 * cell; y < map.image.height; ++y)
    for (int x = 0; x < width; ++x) ink += map.image.at(x, y) == Rgb(1.0f);
  EXPECT_GT(ink, 2 * 7) << "at least the two end labels";
  // --heatmap-scale linear: the same counts, a linear range.
  const ReadableHeatmap linear =
      ReadableEffectHeatmap(film, Effect::kShadows, HeatmapScale::kLinear, true);
  EXPECT_FALSE(linear.range.log);
  EXPECT_EQ(linear.image.height, height + LegendHeight(width));
}

// With a uniform effect on, every pixel "spent extra rays": the old combined map is one
// colour. The readable one shows the total rays per pixel, tinted where adaptive methods
// refined.
TEST(ReadableHeatmap, CombinedMapIsInformativeWithAUniformEffect) {
  const int width = 32, height = 8;
  RenderSettings settings;
  settings.aa = {Method::kTum, 16};
  settings.shadows = {Method::kUniform, 16};
  Film film(width, height, kTrackAll);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      // Columns 0-7: 5 camera rays, a shadow point each; 8-23: a mirror doubles the
      // points; 24-31: TUM refined, 21 camera rays.
      const bool refined = x >= 24, mirror = x >= 8 && x < 24;
      const uint32_t camera = refined ? 21 : 5, shadow_points = mirror ? 2 * camera : camera;
      PixelCounts counts = EffectCounts(Effect::kAa, 1, camera, refined);
      counts.effect(Effect::kShadows) =
          EffectCounts(Effect::kShadows, shadow_points, 16 * shadow_points)
              .effect(Effect::kShadows);
      counts.rays.camera = camera;
      counts.rays.reflection = mirror ? camera : 0;
      counts.rays.shadow = 16 * shadow_points;
      film.Set(x, y, Rgb(0.3f), counts);
    }
  const Image old_map = CombinedHeatmap(film, settings);
  EXPECT_EQ(old_map.at(0, 0), old_map.at(12, 0)) << "the old map cannot tell these apart";
  const ReadableHeatmap map = ReadableCombinedHeatmap(film, settings, HeatmapScale::kAuto);
  EXPECT_EQ(map.range.low, 5 + 16 * 5);
  EXPECT_EQ(map.range.high, 21 + 16 * 21);
  EXPECT_FALSE(map.range.log) << "85 to 357: less than 10x";
  ASSERT_EQ(map.image.height, height + LegendHeight(width));
  const Rgb background = map.image.at(0, 0), shadowed = map.image.at(12, 0),
            refined = map.image.at(28, 0);
  EXPECT_NE(background, shadowed);
  EXPECT_LT(Luminance(background), Luminance(shadowed)) << "more rays, lighter";
  EXPECT_EQ(shadowed.x, shadowed.y) << "a uniform method does not tint";
  EXPECT_EQ(shadowed.y, shadowed.z);
  EXPECT_GT(refined.x, 2 * refined.y) << "TUM refined: aa red";
  ExpectDisplayed(map.image, 28, 0, Rgb(1, 0, 0) * (0.15f + 0.85f * 1.0f), "refined, most rays");
}

}  // namespace
}  // namespace adaptrace
