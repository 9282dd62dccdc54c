// The sampler choice (RenderSettings::sampler) in renders: a Sobol stream's samples are
// stratified prefixes, its images do not depend on threads or tiles, and every domain's
// error falls faster than with independent samples on the paper's scenes.

#include <adaptrace/render/renderer.h>
#include <adaptrace/report/metrics.h>
#include <adaptrace/scene/builtin_scenes.h>
#include <adaptrace/scene/render_settings.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sampler_renders.h"

namespace adaptrace {
namespace {

using testing::Convergence;
using testing::Measure;
using testing::RenderSmall;

TEST(Sampler, NamesRoundTrip) {
  for (SampleSequence s : {SampleSequence::kIndependent, SampleSequence::kSobol})
    EXPECT_EQ(ParseSampler(SamplerName(s)), s);
  EXPECT_FALSE(ParseSampler("halton"));
}

TEST(Sampler, SobolStreamsGiveStratifiedPrefixes) {
  // Each quarter of the unit square holds a quarter of every power-of-two prefix of 4 or
  // more, in a pixel's film stream and a child stream alike; each 1/16 of [0, 1) one
  // sixteenth of a time stream's prefixes of 16 or more.
  const RandomStream pixel = PixelStream(3, 10, 20, SampleSequence::kSobol);
  for (const RandomStream& stream : {pixel.Child(1), pixel.Child(77).Child(5)}) {
    for (int n = 4; n <= 256; n *= 2) {
      int quarters[4] = {};
      for (int k = 0; k < n; ++k) {
        const Vec2 u = stream.Uniform2D(static_cast<uint64_t>(k));
        ++quarters[(u.x >= 0.5f ? 1 : 0) + (u.y >= 0.5f ? 2 : 0)];
      }
      for (int q : quarters) EXPECT_EQ(q, n / 4) << n;
    }
  }
  const RandomStream time = pixel.Child(9).WithDimensions(4);
  for (int n = 16; n <= 256; n *= 2) {
    std::vector<int> bins(16, 0);
    for (int k = 0; k < n; ++k) ++bins[static_cast<int>(time.Uniform(k) * 16)];
    for (int b : bins) EXPECT_EQ(b, n / 16) << n;
  }
}

TEST(Sampler, IndependentStreamsIgnoreDimensionsAndSobolOnesDoNot) {
  const RandomStream a(5), b(5, SampleSequence::kSobol);
  EXPECT_EQ(a.Uniform2D(3).x, a.WithDimensions(2).Uniform2D(3).x);
  EXPECT_NE(b.Uniform2D(3).x, b.WithDimensions(2).Uniform2D(3).x);
  EXPECT_EQ(b.Child(4).sequence(), SampleSequence::kSobol);
}

TEST(Sampler, SobolImagesDoNotDependOnThreadsOrTiles) {
  RenderSettings settings;
  settings.sampler = SampleSequence::kSobol;
  settings.aa = {Method::kTum, 64, 0.02f};
  settings.shadows = {Method::kUniform, 16, 0};
  settings.glossy = {Method::kUniform, 8, 0};
  const RenderResult one = RenderSmall("fig7", settings, 1, 16);
  const RenderResult two = RenderSmall("fig7", settings, 2, 5);
  for (int y = 0; y < one.film.height(); ++y)
    for (int x = 0; x < one.film.width(); ++x)
      ASSERT_EQ(one.film.colour(x, y), two.film.colour(x, y)) << x << ", " << y;
  EXPECT_EQ(one.rays().total(), two.rays().total());
}

// relMSE of `effect`'s uniform method at N rays under a sampler against a converged
// reference, at N = 16 and N = 256: the error's slope and its level at 256.
struct DomainCase {
  const char* scene;
  Effect effect;
  Method uniform;
};

// Glossy lobes are not here: lobe-only, in fig7 lobe rays that hit the light dominate the
// error whatever the sampler; sampling the light at glossy points (MIS, tests/
// glossy_mis_test.cpp) is what removes it.
class SamplerConvergence : public ::testing::TestWithParam<DomainCase> {};

TEST_P(SamplerConvergence, SobolConvergesFasterThanIndependent) {
  const DomainCase& c = GetParam();
  const Convergence independent =
      Measure(c.scene, c.effect, c.uniform, SampleSequence::kIndependent);
  const Convergence sobol = Measure(c.scene, c.effect, c.uniform, SampleSequence::kSobol);
  // Independent samples give relMSE ~ 1/N at best (slope -1; less where rare bright
  // samples dominate, as lobe rays that hit the light). Sobol: steeper than 1/N, and at
  // 256 rays at most half the error.
  EXPECT_LT(sobol.slope, -1.15) << EffectName(c.effect);
  EXPECT_LT(sobol.slope, independent.slope) << EffectName(c.effect);
  EXPECT_LT(sobol.error_at_256, 0.5 * independent.error_at_256) << EffectName(c.effect);
}

INSTANTIATE_TEST_SUITE_P(Domains, SamplerConvergence,
                         ::testing::Values(DomainCase{"fig5", Effect::kShadows, Method::kUniform},
                                           DomainCase{"fig3", Effect::kAa, Method::kUniform},
                                           DomainCase{"lens", Effect::kDof, Method::kUniform}),
                         [](const auto& info) {
                           return std::string(EffectName(info.param.effect));
                         });

}  // namespace
}  // namespace adaptrace
