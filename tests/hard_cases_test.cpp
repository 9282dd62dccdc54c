// The hard-case scenes: each twin is its scene without the feature, and the feature is
// really in the image (a uniform render of the scene and of its twin differ where it is).

#include <adaptrace/render/renderer.h>
#include <adaptrace/scene/hard_cases.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace adaptrace {

// Test names and failure messages name the case (found by argument-dependent lookup).
void PrintTo(const HardCase& c, std::ostream* os) { *os << c.name; }

namespace {

class HardCaseTest : public ::testing::TestWithParam<HardCase> {};

TEST_P(HardCaseTest, TwinDiffersOnlyByTheFeature) {
  const SceneDescription with = GetParam().make(true), without = GetParam().make(false);
  EXPECT_EQ(with.name, "builtin:" + GetParam().name);
  EXPECT_EQ(without.name, "builtin:" + GetParam().name + "-featureless");
  EXPECT_EQ(with.materials.size(), without.materials.size());
  const size_t extra = (with.spheres.size() - without.spheres.size()) +
                       (with.quads.size() - without.quads.size()) +
                       (with.quad_lights.size() - without.quad_lights.size());
  EXPECT_GT(extra, 0u);
  EXPECT_LE(without.spheres.size(), with.spheres.size());
  EXPECT_LE(without.quads.size(), with.quads.size());
  EXPECT_LE(without.quad_lights.size(), with.quad_lights.size());
  EXPECT_NE(with.render[GetParam().effect].method, Method::kBaseline);
}

// The largest difference of mean brightness over 8 x 8 blocks between two renders.
double LargestBlockDifference(const Film& a, const Film& b) {
  double largest = 0;
  for (int by = 0; by + 8 <= a.height(); by += 8)
    for (int bx = 0; bx + 8 <= a.width(); bx += 8) {
      double sum = 0;
      for (int y = by; y < by + 8; ++y)
        for (int x = bx; x < bx + 8; ++x) {
          const Rgb d = a.colour(x, y) - b.colour(x, y);
          sum += (d.x + d.y + d.z) / 3;
        }
      largest = std::max(largest, std::abs(sum / 64));
    }
  return largest;
}

TEST_P(HardCaseTest, FeatureShowsInAUniformRender) {
  const HardCase& c = GetParam();
  RenderOptions options;
  SceneDescription with = c.make(true), without = c.make(false);
  for (SceneDescription* d : {&with, &without}) {
    d->image = {96, 72};
    options.settings = d->render;
  }
  options.settings[c.effect] = {c.effect == Effect::kAa ? Method::kStratified : Method::kUniform,
                                64, 0};
  options.threads = 2;
  const RenderResult a = Render(Scene(with), options), b = Render(Scene(without), options);
  // A feature of a few per cent of a block's brightness at least: seen, not noise.
  EXPECT_GT(LargestBlockDifference(a.film, b.film), 0.02) << c.name;
}

INSTANTIATE_TEST_SUITE_P(AllCases, HardCaseTest, ::testing::ValuesIn(HardCases()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace adaptrace
