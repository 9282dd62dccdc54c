// The in-feature error of `compare` on the hard-case scenes (report/feature_error.h): the
// feature's pixels, the amplitude kept, and the columns in the report.

#include <adaptrace/report/feature_error.h>
#include <adaptrace/scene/builtin_scenes.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "test_support.h"

namespace adaptrace {
namespace {

using testing::FreshFolder;
using testing::ReadText;
using testing::RunCli;

Image Flat(int w, int h, Rgb c) {
  Image image(w, h);
  for (Rgb& p : image.pixels) p = c;
  return image;
}

TEST(FeatureError, MaskAmplitudeAndBiasOnSyntheticImages) {
  const Image featureless = Flat(4, 2, {0.5f, 0.5f, 0.5f});
  Image reference = featureless;
  reference.at(1, 0) = {0.1f, 0.1f, 0.1f};     // the feature: a dark pixel...
  reference.at(2, 1) = {0.9f, 0.9f, 0.9f};     // ... and a bright one
  reference.at(3, 1) = {0.51f, 0.51f, 0.51f};  // 2%: below the threshold, noise
  FeatureReference feature;
  feature.twin = "synthetic";
  feature.featureless = featureless;
  feature.mask = FeatureMask(reference, featureless);
  EXPECT_EQ(feature.mask, std::vector<uint8_t>({0, 1, 0, 0, 0, 0, 1, 0}));

  // Half the feature kept: amplitude 0.5 exactly; a render as the reference: 1 and no error.
  Image half = featureless;
  half.at(1, 0) = {0.3f, 0.3f, 0.3f};
  half.at(2, 1) = {0.7f, 0.7f, 0.7f};
  const FeatureErrors h = MeasureFeature(half, reference, feature);
  EXPECT_NEAR(h.amplitude, 0.5, 1e-6);
  EXPECT_GT(h.rel_mse, 0);
  EXPECT_NEAR(h.bias, 0.0, 1e-6);  // +0.2 and -0.2 cancel
  const FeatureErrors full = MeasureFeature(reference, reference, feature);
  EXPECT_NEAR(full.amplitude, 1.0, 1e-9);
  EXPECT_EQ(full.rel_mse, 0);
  const FeatureErrors lost = MeasureFeature(featureless, reference, feature);
  EXPECT_NEAR(lost.amplitude, 0.0, 1e-9);
  // A render 10% too bright everywhere: bias +10% inside the feature.
  Image bright = reference;
  for (Rgb& p : bright.pixels) p = p * 1.1f;
  EXPECT_NEAR(MeasureFeature(bright, reference, feature).bias, 0.1, 1e-5);
}

TEST(FeatureError, OnlyTheHardCaseScenesHaveATwin) {
  const SceneDescription wires = MakeBuiltinScene("wires");
  SceneDescription sized = wires;
  sized.image = {40, 30};
  sized.render.sampler = SampleSequence::kIndependent;
  const auto twin = FeaturelessTwin("builtin:wires", sized);
  ASSERT_TRUE(twin.has_value());
  EXPECT_EQ(twin->name, "builtin:wires-featureless");
  EXPECT_EQ(twin->image.width, 40);
  EXPECT_EQ(twin->render.sampler, SampleSequence::kIndependent);
  EXPECT_LT(twin->quads.size(), wires.quads.size());
  EXPECT_FALSE(FeaturelessTwin("builtin:fig3", sized).has_value());
  EXPECT_FALSE(FeaturelessTwin("wires", sized).has_value());
  EXPECT_FALSE(FeaturelessTwin("builtin:wires-featureless", sized).has_value());
}

TEST(FeatureErrorCli, CompareOfAHardCaseReportsTheFeatureColumns) {
  const auto folder = FreshFolder("compare_feature");
  const auto out = folder / "report";
  const auto run = RunCli(
      "compare builtin:fast --effect motion --methods none,uniform,adaptive --width 40 "
      "--height 30 --max 16 --reference-rays 32 --threads 2 --out '" +
          out.string() + "' --cache '" + (folder / "cache").string() + "'",
      folder);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("featureless reference, builtin:fast-featureless"), std::string::npos)
      << run.err;
  const auto json = nlohmann::json::parse(ReadText(out / "results.json"));
  ASSERT_TRUE(json["feature"].is_object());
  EXPECT_EQ(json["feature"]["featureless"], "builtin:fast-featureless");
  EXPECT_GT(json["feature"]["pixels"].get<int>(), 0);
  const auto& runs = json["runs"];
  ASSERT_EQ(runs.size(), 3u);
  // No motion blur draws the ball where it is at time 0, not its streak: little of it kept.
  EXPECT_LT(runs[0]["feature_amplitude"].get<double>(), 0.5);
  // Uniform temporal sampling converges to the streak: more of it, less error in it (16 rays
  // against a 32-ray reference are both noisy, hence no tighter bound).
  EXPECT_GT(runs[1]["feature_amplitude"].get<double>(), 0.5);
  EXPECT_GT(runs[1]["feature_amplitude"].get<double>(), runs[0]["feature_amplitude"].get<double>());
  EXPECT_LT(runs[1]["feature_relmse"].get<double>(), runs[0]["feature_relmse"].get<double>());
  for (const auto& r : runs) EXPECT_GE(r["feature_relmse"].get<double>(), 0);
  EXPECT_FALSE(json["uniform_curve"]["points"][0]["feature_relmse"].is_null());
  const std::string html = ReadText(out / "index.html");
  EXPECT_NE(html.find("<th data-key=\"feature_amplitude\""), std::string::npos);
  EXPECT_NE(html.find("id=\"feature-note\""), std::string::npos);
  // Other scenes: the keys are there, null.
  const auto plain = RunCli(
      "compare builtin:fig8 --effect motion --methods uniform --width 8 "
      "--height 6 --max 4 --reference-rays 8 --no-uniform-curve -q --out '" +
          (folder / "plain").string() + "' --cache '" + (folder / "cache").string() + "'",
      folder);
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  const auto plain_json = nlohmann::json::parse(ReadText(folder / "plain" / "results.json"));
  EXPECT_TRUE(plain_json["feature"].is_null());
  EXPECT_TRUE(plain_json["runs"][0]["feature_amplitude"].is_null());
}

}  // namespace
}  // namespace adaptrace
