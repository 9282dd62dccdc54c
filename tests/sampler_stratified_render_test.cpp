// The stratified sampler in renders: images that do not depend on threads or tiles, the
// effects that already stratify on their own (--aa stratified, --motion jittered) working
// under it, and every camera and light domain converging faster than with independent
// samples on the paper's scenes.

#include <adaptrace/render/renderer.h>
#include <adaptrace/report/metrics.h>
#include <adaptrace/scene/builtin_scenes.h>
#include <adaptrace/scene/render_settings.h>
#include <adaptrace/scene/scene_file.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sampler_renders.h"

namespace adaptrace {
namespace {

using testing::Convergence;
using testing::Measure;
using testing::RenderSmall;

TEST(StratifiedSampler, NameAndSceneKeyRoundTrip) {
  EXPECT_EQ(SamplerName(SampleSequence::kStratified), "stratified");
  EXPECT_EQ(ParseSampler("stratified"), SampleSequence::kStratified);
  const SceneDescription read =
      ParseSceneText(R"({"render": {"sampler": "stratified"}})", "sampler.json", ".");
  EXPECT_EQ(read.render.sampler, SampleSequence::kStratified);
  EXPECT_EQ(ParseSceneText(SceneToJson(read), "written.json", ".").render.sampler,
            SampleSequence::kStratified);
}

TEST(StratifiedSampler, ImagesDoNotDependOnThreadsOrTiles) {
  RenderSettings settings;
  settings.sampler = SampleSequence::kStratified;
  settings.aa = {Method::kTum, 64, 0.02f};
  settings.shadows = {Method::kTpm, 64, 0.01f};
  settings.glossy = {Method::kAdaptive, 16, 0.05f};
  settings.motion = {Method::kJittered, 4, 0};
  const RenderResult one = RenderSmall("fig7", settings, 1, 16);
  const RenderResult two = RenderSmall("fig7", settings, 2, 5);
  for (int y = 0; y < one.film.height(); ++y)
    for (int x = 0; x < one.film.width(); ++x)
      ASSERT_EQ(one.film.colour(x, y), two.film.colour(x, y)) << x << ", " << y;
  EXPECT_EQ(one.rays().total(), two.rays().total());
}

// relMSE of `effect` under `method` with N rays against a converged reference from another
// seed (so the reference shares no samples), at N = 16 and 256: its slope and level at 256.
struct DomainCase {
  const char* scene;
  Effect effect;
  Method method;
};

class StratifiedConvergence : public ::testing::TestWithParam<DomainCase> {};

TEST_P(StratifiedConvergence, FasterThanIndependent) {
  const DomainCase& c = GetParam();
  const Convergence independent =
      Measure(c.scene, c.effect, c.method, SampleSequence::kIndependent, 77);
  const Convergence stratified =
      Measure(c.scene, c.effect, c.method, SampleSequence::kStratified, 77);
  // Independent: slope about -1. Stratified: steeper, and at most half the error at 256.
  EXPECT_LT(stratified.slope, -1.15) << EffectName(c.effect);
  EXPECT_LT(stratified.slope, independent.slope) << EffectName(c.effect);
  EXPECT_LT(stratified.error_at_256, 0.5 * independent.error_at_256) << EffectName(c.effect);
}

INSTANTIATE_TEST_SUITE_P(Domains, StratifiedConvergence,
                         ::testing::Values(DomainCase{"fig5", Effect::kShadows, Method::kUniform},
                                           DomainCase{"fig3", Effect::kAa, Method::kUniform},
                                           DomainCase{"lens", Effect::kDof, Method::kUniform}),
                         [](const auto& info) {
                           return std::string(EffectName(info.param.effect));
                         });

TEST(StratifiedSampler, StratifiedAntialiasingKeepsItsStrata) {
  // --aa stratified places sample j in stratum j itself and takes only the jitter inside it
  // from the stream: under any sampler the jitter is uniform, so the error stays that of
  // classic stratification (within noise of the independent one).
  const Convergence independent =
      Measure("fig3", Effect::kAa, Method::kStratified, SampleSequence::kIndependent);
  const Convergence stratified =
      Measure("fig3", Effect::kAa, Method::kStratified, SampleSequence::kStratified);
  EXPECT_LT(stratified.error_at_256, 1.5 * independent.error_at_256);
  EXPECT_LT(stratified.slope, -1.15);
}

TEST(StratifiedSampler, JitteredMotionBlurKeepsItsStrata) {
  // --motion jittered under the stratified sampler converges on fig8's motion blur no slower
  // than under independent samples (its strata are its own; the sampler gives the jitter).
  const auto error = [](SampleSequence sampler, int rays) {
    RenderSettings reference_settings;
    reference_settings.motion = {Method::kJittered, 1024, 0};
    const Image reference = RenderSmall("fig8", reference_settings, 2, 16, 77).film.ToImage();
    RenderSettings s;
    s.sampler = sampler;
    s.motion = {Method::kJittered, rays, 0};
    return RelativeMse(RenderSmall("fig8", s, 2, 16).film.ToImage(), reference);
  };
  const double independent = error(SampleSequence::kIndependent, 64);
  const double stratified = error(SampleSequence::kStratified, 64);
  EXPECT_LT(stratified, 1.5 * independent);
  EXPECT_LT(error(SampleSequence::kStratified, 256), 0.5 * stratified);
}

}  // namespace
}  // namespace adaptrace
