// --glossy auto's domain (render/glossy_auto.h) against fake pair values: the gate on pairs
// that all agree keeps a point sampling past the minimum until a feature its first samples
// missed can show, pairs that differ stop on the estimate, every gate only adds samples; the
// minimum's scaling with the target; and the lobe test (lobe_gate.h) at both densities.

#include <adaptrace/render/glossy_auto.h>
#include <adaptrace/render/lobe_gate.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

namespace adaptrace {
namespace {

// Pair k has value value(k); every lobe ray hits the same surface unless `key_of` says so.
struct FakePairs {
  std::function<Rgb(int)> value;
  std::function<SurfaceKey(int)> key_of = [](int) { return SurfaceKey{true, 0, -1, {0, 1, 0}, 1}; };
  int drawn = 0;
  void operator()(int begin, int end, Rgb* values, SurfaceKey* keys) {
    for (int k = begin; k < end; ++k) {
      values[k - begin] = value(k);
      keys[k - begin] = key_of(k);
    }
    drawn = end;
  }
};

AutoSettings Settings() {
  AutoSettings s;
  s.min_samples = 16;
  s.gated_samples = 64;
  s.max_samples = 512;
  s.target_error = 1e-4f;
  s.variance_exponent = kGlossyAutoVarianceExponent;
  return s;
}

TEST(GlossyAuto, ValuesAgreeWithinTheTolerance) {
  EXPECT_TRUE(GlossyValuesAgree(Rgb(0.0f), Rgb(0.0f)));
  EXPECT_TRUE(GlossyValuesAgree(Rgb(0.0f), Rgb(1e-25f)));  // a light sample deep in the tail
  EXPECT_TRUE(GlossyValuesAgree(Rgb(0.5f), Rgb(0.50001f)));
  EXPECT_FALSE(GlossyValuesAgree(Rgb(0.5f), Rgb(0.501f)));
  EXPECT_FALSE(GlossyValuesAgree(Rgb(0.0f), Rgb(0.0f, 0.0f, 1e-3f)));
}

// A lobe that sees black everywhere its first 32 samples went and a bright object at sample
// 40: the agreeing pairs show no spread, but the gate keeps the point sampling to the floor,
// where the object shows and the estimate takes over.
TEST(GlossyAuto, PairsThatAllAgreeSampleToTheGatedFloor) {
  FakePairs pairs{[](int k) { return k == 40 ? Rgb(2.0f) : Rgb(0.0f); }};
  GlossyAutoDomain<FakePairs&> domain{pairs, false, {}};
  const AutoResult result = Auto(domain, Settings());
  EXPECT_GE(result.samples, 64);
  EXPECT_GT(result.colour.x, 0.0f);
  EXPECT_FALSE(domain.agree);
}

// Truly constant pairs (the black sky) stop at the floor, never beyond it.
TEST(GlossyAuto, ConstantPairsStopAtTheGatedFloor) {
  FakePairs pairs{[](int) { return Rgb(0.25f); }};
  GlossyAutoDomain<FakePairs&> domain{pairs, false, {}};
  const AutoResult result = Auto(domain, Settings());
  EXPECT_EQ(result.samples, 64);
  EXPECT_TRUE(domain.agree);
  EXPECT_EQ(result.error, 0.0f);
}

// Pairs that differ a little on one surface, with no emitter in the lobe: the estimate is
// below the target at the minimum, so the point stops there.
TEST(GlossyAuto, PairsThatDifferStopOnTheEstimate) {
  FakePairs pairs{[](int k) { return Rgb(0.3f + 0.001f * static_cast<float>(k % 4)); }};
  GlossyAutoDomain<FakePairs&> domain{pairs, false, {}};
  const AutoResult result = Auto(domain, Settings());
  EXPECT_EQ(result.samples, 16);
  EXPECT_FALSE(domain.agree);
  EXPECT_LT(result.error, 1e-4f);
}

// The same pairs with an emitter in the lobe, or with lobe rays on two surfaces, sample to
// the floor: the gates only add samples.
TEST(GlossyAuto, EmitterAndSurfaceGatesRaiseTheFloor) {
  const auto value = [](int k) { return Rgb(0.3f + 0.001f * static_cast<float>(k % 4)); };
  FakePairs lit{value};
  GlossyAutoDomain<FakePairs&> emitter{lit, true, {}};
  EXPECT_EQ(Auto(emitter, Settings()).samples, 64);
  FakePairs edge{value, [](int k) { return SurfaceKey{true, k == 3 ? 1 : 0, -1, {0, 1, 0}, 1}; }};
  GlossyAutoDomain<FakePairs&> surfaces{edge, false, {}};
  EXPECT_EQ(Auto(surfaces, Settings()).samples, 64);
}

// The forced minimum falls with sqrt(target) down to kGlossyAutoFewestSamples and never
// rises above the nested one; the gated floor stays 4 times it, within the nested floor.
TEST(GlossyAuto, MinimumFallsWithTheSquareRootOfTheTarget) {
  const auto scaled = [](float target) {
    AutoSettings s;
    s.min_samples = 16, s.gated_samples = 64, s.max_samples = 512, s.target_error = target;
    ScaleGlossyAutoMinimum(s);
    return s;
  };
  EXPECT_EQ(scaled(1e-5f).min_samples, 16);  // 0.1 / sqrt(1e-5) = 32: the nested 16
  EXPECT_EQ(scaled(1e-5f).gated_samples, 64);
  EXPECT_EQ(scaled(1e-4f).min_samples, 16);  // 10
  EXPECT_EQ(scaled(3e-4f).min_samples, 8);   // 5.8
  EXPECT_EQ(scaled(3e-4f).gated_samples, 32);
  EXPECT_EQ(scaled(1e-3f).min_samples, 4);  // 3.2
  EXPECT_EQ(scaled(1e-1f).min_samples, 4);  // never below the fewest
  EXPECT_EQ(scaled(1e-1f).gated_samples, 16);
  EXPECT_EQ(scaled(0.0f).min_samples, 16);  // no target: the nested minimum
  AutoSettings few;
  few.min_samples = 2, few.gated_samples = 2, few.max_samples = 2, few.target_error = 1e-1f;
  ScaleGlossyAutoMinimum(few);
  EXPECT_EQ(few.min_samples, 2);
  EXPECT_EQ(few.gated_samples, 2);
}

// A 0.1 x 0.1 light 5 above the origin, facing down; the lobe's axis tilted by `degrees`
// from straight up. Exponent 87 (roughness 0.15): the lobe down to 1e-3 of its peak is
// 22.6 degrees wide, down to 1e-6 31.4 degrees; the light's own radius is 0.8 degrees.
bool SeesLight(float degrees, float density) {
  const std::vector<QuadLightCorners> lights = {
      QuadLightCorners(QuadLight{{-0.05f, 5, -0.05f}, {0.1f, 0, 0}, {0, 0, 0.1f}, Rgb(10.0f)})};
  const float a = degrees * kPi / 180;
  return EmitterInLobe(lights, Vec3(0.0f), {std::sin(a), std::cos(a), 0}, 87, density);
}

TEST(LobeGate, EmitterInLobeDownToTheGivenDensity) {
  EXPECT_TRUE(SeesLight(0, kLobeGateDensity));
  EXPECT_TRUE(SeesLight(21, kLobeGateDensity));
  EXPECT_FALSE(SeesLight(27, kLobeGateDensity));
  EXPECT_TRUE(SeesLight(27, kLobeOnlyDensity));  // the wider lobe: no lobe-only sampling
  EXPECT_TRUE(SeesLight(31, kLobeOnlyDensity));
  EXPECT_FALSE(SeesLight(34, kLobeOnlyDensity));
  EXPECT_FALSE(SeesLight(180, kLobeOnlyDensity));
}

TEST(LobeGate, ALightsBackIsNotInTheLobe) {
  const std::vector<QuadLightCorners> lights = {
      QuadLightCorners(QuadLight{{-0.05f, 5, -0.05f}, {0.1f, 0, 0}, {0, 0, 0.1f}, Rgb(10.0f)})};
  EXPECT_FALSE(EmitterInLobe(lights, {0, 10, 0}, {0, -1, 0}, 87, kLobeOnlyDensity));
  EXPECT_TRUE(EmitterInLobe(lights, {0, 0, 0}, {0, 1, 0}, 87, kLobeOnlyDensity));
}

// A maximum that is no power of two times the first count (glossy rays 200: 100 pairs, after
// 64): the last step's samples stay within the blocks, and the mean is the samples' mean
// (it was 1.04 for samples of 1, the rest having run into the running total).
TEST(GlossyAuto, ACappedLastStepKeepsTheMean) {
  FakePairs pairs{[](int) { return Rgb(1.0f); }};
  GlossyAutoDomain<FakePairs&> domain{pairs, true, {}};  // gated: on to the maximum
  AutoSettings s = Settings();
  s.max_samples = 100, s.gated_samples = 100;
  const AutoResult result = Auto(domain, s);
  EXPECT_EQ(result.samples, 100);
  EXPECT_EQ(result.colour.x, 1.0f);
}

}  // namespace
}  // namespace adaptrace
