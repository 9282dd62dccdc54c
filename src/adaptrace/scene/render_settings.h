#pragma once
// How each distributed effect is sampled: its method, its ray count (the count for uniform
// methods, the maximum for adaptive ones) and the adaptive parameters. The names are the
// paper's and are an interface: scene files and CLI flags use them.

#include <adaptrace/util/random.h>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace adaptrace {

enum class Effect { kAa, kShadows, kGlossy, kMotion, kDof };
inline constexpr int kEffectCount = 5;
inline constexpr Effect kAllEffects[kEffectCount] = {Effect::kAa, Effect::kShadows, Effect::kGlossy,
                                                     Effect::kMotion, Effect::kDof};

// Every method of every effect. Which are valid for an effect: MethodsOf(effect).
enum class Method {
  // The effect without distributed rays, one deterministic ray as in Whitted's tracer: aa
  // none (the pixel centre), shadows hard (the light's centre), glossy mirror, motion none
  // (shutter time 0), dof none (pinhole). kNone, kHard and kMirror name it per effect.
  kBaseline,
  kUniform,             // N uniformly random samples (motion: N times evenly spread)
  kStratified,          // aa: N jittered samples on a sqrt(N) x sqrt(N) grid
  kJittered,            // motion: one random time in each of N equal slices of the shutter
  kSqm,                 // stratified quadrant method (aa, shadows)
  kFum,                 // full uniform method (aa)
  kTum,                 // thresholded uniform method (aa)
  kFpm,                 // full penumbra method (shadows)
  kTpm,                 // thresholded penumbra method (shadows)
  kAdaptive,            // glossy: 4 test rays then doubling; motion: 5 test times then full N
  kAuto,                // every effect: statistical stopping at a target error (auto_method.h)
  kNone = kBaseline,    // aa, motion, dof
  kHard = kBaseline,    // shadows
  kMirror = kBaseline,  // glossy
};

struct EffectSettings {
  Method method = Method::kBaseline;
  int rays = 256;          // N for uniform methods; the maximum for adaptive ones
  float eps = 0.05f;       // the paper's epsilon: colour difference that triggers refinement
  int sqm_depth = 3;       // SQM: levels of quadrant recursion below the first 4 samples
  bool sqm_reuse = false;  // SQM: keep the parent level's samples (the paper discards them)
  bool operator==(const EffectSettings&) const = default;
};

// How quad lights are sampled (render/quad_light_sampling.h): uniformly over their area, or
// over the solid angle of their part above the shading point's horizon.
enum class LightSampling : uint8_t { kArea, kSolidAngle };
// What --target-error bounds (--target-scope): the image's relMSE, the mean of its pixels'
// (image: the auto methods spend rays where they lower that mean most, so a pixel may end
// above the target where others are below it, exact ones at 0), or every pixel's own
// (pixel: the image's relMSE then ends below the target, far below where many pixels are
// exact).
enum class TargetScope : uint8_t { kImage, kPixel };
// The default --target-error: the default scene at 320x240 shows no visible noise there
// (docs/benchmarks.md, "auto").
inline constexpr float kDefaultTargetError = 2e-4f;
// The target a --time-budget without --target-error samples to: none a pixel reaches, so the
// time (or the maximum) decides.
inline constexpr float kUnreachableTargetError = 1e-12f;

struct RenderSettings {
  EffectSettings aa{Method::kBaseline, 256, 0.05f};
  EffectSettings shadows{Method::kBaseline, 256, 0.01f};
  EffectSettings glossy{Method::kBaseline, 256, 0.05f};
  EffectSettings motion{Method::kBaseline, 256, 0.01f};
  EffectSettings dof{Method::kBaseline, 256, 0.05f};
  // Where every domain's samples come from (pixel position, lens, time, light, lobe).
  SampleSequence sampler = SampleSequence::kSobol;
  // Where the shadow rays of every method that samples a quad light aim.
  LightSampling light_sampling = LightSampling::kSolidAngle;
  // Whether glossy points sample the lights too, combined with the lobe by MIS
  // (render/glossy_light_sampling.h); off: the lobe alone, as the paper does.
  bool glossy_mis = true;
  // The relMSE of each point's mean that the `auto` methods sample to (--target-error).
  float target_error = kDefaultTargetError;
  TargetScope target_scope = TargetScope::kImage;
  bool operator==(const RenderSettings&) const = default;

  EffectSettings& operator[](Effect e);
  const EffectSettings& operator[](Effect e) const;
};

// Largest ray count accepted for one effect at one point.
inline constexpr int kMaxRaysPerPoint = 1 << 20;

// "aa", "shadows", "glossy", "motion", "dof": the keys of scene files, flags and stats.
std::string_view EffectName(Effect effect);
// The effect called `name`, or nothing.
std::optional<Effect> FindEffect(std::string_view name);
// The CLI/scene-file names of an effect's methods, in documentation order, e.g. for aa:
// none, uniform, stratified, sqm, fum, tum.
std::vector<std::string_view> MethodNames(Effect effect);
std::string_view MethodName(Effect effect, Method method);
// The method called `name` for `effect`, or nothing when the effect has no such method.
std::optional<Method> ParseMethod(Effect effect, std::string_view name);

// The paper's adaptive methods (a test with an eps); `auto` is not one of them.
bool IsAdaptive(Method method);
// Whether some pixel effect (aa, motion, dof) is `auto`: the pixel's estimator then decides
// its camera samples over all of them at once.
bool UsesPixelAuto(const RenderSettings& settings);
// Whether a nested effect (shadows, glossy) is `auto`: its points then stop on their own
// estimated error, and the film keeps a per-pixel estimate from them.
bool UsesNestedAuto(const RenderSettings& settings);

// "independent", "sobol": the names of --sampler and the scene files' "sampler".
std::string_view SamplerName(SampleSequence sampler);
std::optional<SampleSequence> ParseSampler(std::string_view name);

// "image", "pixel": the names of --target-scope and the scene files' "target_scope".
std::string_view TargetScopeName(TargetScope scope);
std::optional<TargetScope> ParseTargetScope(std::string_view name);

// "area", "solid-angle": the names of --light-sampling and the scene files' "light_sampling".
std::string_view LightSamplingName(LightSampling sampling);
std::optional<LightSampling> ParseLightSampling(std::string_view name);

// Every effect's settings, plus the rules between effects: one adaptive method at most in
// the pixel domain (an adaptive antialiasing method and adaptive motion blur would both
// decide the same pixel's camera rays).
void ValidateRenderSettings(const RenderSettings& settings, const std::string& where);

// Refuses a target error that is not a finite number > 0: throws InputError whose message
// starts with `where`.
void ValidateTargetError(float target_error, const std::string& where);

// Refuses ray counts < 1 or > kMaxRaysPerPoint, negative eps, SQM depths outside 0..8:
// throws InputError whose message starts with `where`.
void ValidateEffectSettings(Effect effect, const EffectSettings& settings,
                            const std::string& where);

}  // namespace adaptrace
