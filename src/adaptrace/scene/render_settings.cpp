#include <adaptrace/scene/render_settings.h>
#include <adaptrace/util/errors.h>
#include <fmt/format.h>

#include <cmath>
#include <utility>

namespace adaptrace {

namespace {

using NamedMethod = std::pair<std::string_view, Method>;

const std::vector<NamedMethod>& MethodTable(Effect effect) {
  static const std::vector<NamedMethod> aa = {
      {"none", Method::kNone}, {"uniform", Method::kUniform}, {"stratified", Method::kStratified},
      {"sqm", Method::kSqm},   {"fum", Method::kFum},         {"tum", Method::kTum},
      {"auto", Method::kAuto}};
  static const std::vector<NamedMethod> shadows = {
      {"hard", Method::kHard}, {"uniform", Method::kUniform}, {"sqm", Method::kSqm},
      {"fpm", Method::kFpm},   {"tpm", Method::kTpm},         {"auto", Method::kAuto}};
  static const std::vector<NamedMethod> glossy = {{"mirror", Method::kMirror},
                                                  {"uniform", Method::kUniform},
                                                  {"adaptive", Method::kAdaptive},
                                                  {"auto", Method::kAuto}};
  static const std::vector<NamedMethod> motion = {{"none", Method::kNone},
                                                  {"uniform", Method::kUniform},
                                                  {"jittered", Method::kJittered},
                                                  {"adaptive", Method::kAdaptive},
                                                  {"auto", Method::kAuto}};
  static const std::vector<NamedMethod> dof = {
      {"none", Method::kNone}, {"uniform", Method::kUniform}, {"auto", Method::kAuto}};
  switch (effect) {
    case Effect::kAa:
      return aa;
    case Effect::kShadows:
      return shadows;
    case Effect::kGlossy:
      return glossy;
    case Effect::kMotion:
      return motion;
    case Effect::kDof:
      return dof;
  }
  return aa;
}

}  // namespace

EffectSettings& RenderSettings::operator[](Effect e) {
  return const_cast<EffectSettings&>(std::as_const(*this)[e]);
}

const EffectSettings& RenderSettings::operator[](Effect e) const {
  switch (e) {
    case Effect::kAa:
      return aa;
    case Effect::kShadows:
      return shadows;
    case Effect::kGlossy:
      return glossy;
    case Effect::kMotion:
      return motion;
    case Effect::kDof:
      return dof;
  }
  return aa;
}

std::string_view EffectName(Effect effect) {
  switch (effect) {
    case Effect::kAa:
      return "aa";
    case Effect::kShadows:
      return "shadows";
    case Effect::kGlossy:
      return "glossy";
    case Effect::kMotion:
      return "motion";
    case Effect::kDof:
      return "dof";
  }
  return "?";
}

std::optional<Effect> FindEffect(std::string_view name) {
  for (Effect e : kAllEffects)
    if (EffectName(e) == name) return e;
  return std::nullopt;
}

std::vector<std::string_view> MethodNames(Effect effect) {
  std::vector<std::string_view> names;
  for (const auto& [name, method] : MethodTable(effect)) names.push_back(name);
  return names;
}

std::string_view MethodName(Effect effect, Method method) {
  for (const auto& [name, m] : MethodTable(effect))
    if (m == method) return name;
  return "?";
}

std::optional<Method> ParseMethod(Effect effect, std::string_view name) {
  for (const auto& [known, method] : MethodTable(effect))
    if (known == name) return method;
  return std::nullopt;
}

std::string_view SamplerName(SampleSequence sampler) {
  switch (sampler) {
    case SampleSequence::kSobol:
      return "sobol";
    case SampleSequence::kStratified:
      return "stratified";
    default:
      return "independent";
  }
}

std::optional<SampleSequence> ParseSampler(std::string_view name) {
  if (name == "independent") return SampleSequence::kIndependent;
  if (name == "sobol") return SampleSequence::kSobol;
  if (name == "stratified") return SampleSequence::kStratified;
  return std::nullopt;
}

std::string_view TargetScopeName(TargetScope scope) {
  return scope == TargetScope::kPixel ? "pixel" : "image";
}

std::optional<TargetScope> ParseTargetScope(std::string_view name) {
  if (name == "image") return TargetScope::kImage;
  if (name == "pixel") return TargetScope::kPixel;
  return std::nullopt;
}

std::string_view LightSamplingName(LightSampling sampling) {
  return sampling == LightSampling::kSolidAngle ? "solid-angle" : "area";
}

std::optional<LightSampling> ParseLightSampling(std::string_view name) {
  if (name == "area") return LightSampling::kArea;
  if (name == "solid-angle") return LightSampling::kSolidAngle;
  return std::nullopt;
}

bool IsAdaptive(Method method) {
  switch (method) {
    case Method::kSqm:
    case Method::kFum:
    case Method::kTum:
    case Method::kFpm:
    case Method::kTpm:
    case Method::kAdaptive:
      return true;
    default:
      return false;
  }
}

bool UsesPixelAuto(const RenderSettings& settings) {
  return settings.aa.method == Method::kAuto || settings.motion.method == Method::kAuto ||
         settings.dof.method == Method::kAuto;
}

bool UsesNestedAuto(const RenderSettings& settings) {
  return settings.shadows.method == Method::kAuto || settings.glossy.method == Method::kAuto;
}

void ValidateTargetError(float target_error, const std::string& where) {
  if (!(target_error > 0) || !std::isfinite(target_error))
    throw InputError(
        fmt::format("{}: target error must be a finite number > 0 (a relMSE such as "
                    "1e-4), got {}",
                    where, target_error));
}

void ValidateEffectSettings(Effect effect, const EffectSettings& s, const std::string& where) {
  const std::string_view name = EffectName(effect);
  if (s.rays < 1 || s.rays > kMaxRaysPerPoint)
    throw InputError(fmt::format("{}: {} rays must be between 1 and {}, got {}", where, name,
                                 kMaxRaysPerPoint, s.rays));
  if (!(s.eps >= 0) || !std::isfinite(s.eps))
    throw InputError(
        fmt::format("{}: {} eps must be a finite number >= 0, got {}", where, name, s.eps));
  if (s.sqm_depth < 0 || s.sqm_depth > 8)
    throw InputError(
        fmt::format("{}: {} SQM depth must be between 0 and 8, got {}", where, name, s.sqm_depth));
}

void ValidateRenderSettings(const RenderSettings& settings, const std::string& where) {
  for (Effect e : kAllEffects) ValidateEffectSettings(e, settings[e], where);
  if (IsAdaptive(settings.aa.method) && IsAdaptive(settings.motion.method))
    throw InputError(fmt::format(
        "{}: aa {} and motion adaptive cannot be combined: both decide a pixel's camera rays; "
        "use an adaptive method for one and uniform for the other",
        where, MethodName(Effect::kAa, settings.aa.method)));
  ValidateTargetError(settings.target_error, where);
  // auto decides the pixel's camera samples; so would the paper's pixel methods.
  if (UsesPixelAuto(settings))
    for (Effect e : {Effect::kAa, Effect::kMotion})
      if (IsAdaptive(settings[e].method))
        throw InputError(fmt::format(
            "{}: {} {} cannot be combined with auto on another pixel effect: both decide a "
            "pixel's camera rays; use auto for all of them, or uniform beside auto",
            where, EffectName(e), MethodName(e, settings[e].method)));
}

}  // namespace adaptrace
