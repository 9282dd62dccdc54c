#include <adaptrace/report/captions.h>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cctype>
#include <string_view>
#include <vector>

namespace adaptrace {

namespace {

std::string Upper(std::string_view text) {
  std::string upper(text);
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return upper;
}

std::string SolelyPhrase(Effect e) {
  switch (e) {
    case Effect::kAa:
      return "solely antialiased";
    case Effect::kShadows:
      return "solely soft-shadowed";
    case Effect::kGlossy:
      return "solely glossied";
    case Effect::kMotion:
      return "solely motion-blurred";
    case Effect::kDof:
      return "solely defocused";
  }
  return "?";
}

}  // namespace

std::string RaysPhrase(Effect e) {
  switch (e) {
    case Effect::kAa:
      return "rays per pixel";
    case Effect::kShadows:
      return "shadow rays per point";
    case Effect::kGlossy:
      return "glossy rays per reflective point";
    case Effect::kMotion:
      return "temporal rays per pixel";
    case Effect::kDof:
      return "lens rays per pixel";
  }
  return "rays";
}

std::string EffectTitle(Effect e) {
  switch (e) {
    case Effect::kAa:
      return "antialiasing";
    case Effect::kShadows:
      return "soft shadows";
    case Effect::kGlossy:
      return "glossy reflection";
    case Effect::kMotion:
      return "motion blur";
    case Effect::kDof:
      return "depth of field";
  }
  return "?";
}

std::string MethodCaption(Effect e, Method m, int rays) {
  switch (m) {
    case Method::kBaseline:
      switch (e) {
        case Effect::kAa:
          return "No antialiasing";
        case Effect::kShadows:
          return "Perfect shadows\u2014no soft shadows";
        case Effect::kGlossy:
          return "Perfect reflections\u2014no glossiness";
        case Effect::kMotion:
          return "No motion blur";
        case Effect::kDof:
          return "No depth of field";
      }
      break;
    case Method::kUniform:
      return fmt::format("{} {}", rays, RaysPhrase(e));
    case Method::kStratified:
      return fmt::format("{} stratified {}", rays, RaysPhrase(e));
    case Method::kJittered:
      return fmt::format("{} jittered {}", rays, RaysPhrase(e));
    case Method::kAdaptive:
      return "Adaptive";
    case Method::kAuto:
      return "Auto";
    default:
      return Upper(MethodName(e, m));
  }
  return "?";
}

std::string EffectMethodPhrase(Effect e, Method m) {
  std::string noun;
  switch (e) {
    case Effect::kAa:
      noun = "antialiasing";
      break;
    case Effect::kShadows:
      noun = "soft shadowing";
      break;
    case Effect::kGlossy:
      noun = "glossiness";
      break;
    case Effect::kMotion:
      noun = "motion blur";
      break;
    case Effect::kDof:
      noun = "depth of field";
      break;
  }
  if (m == Method::kAdaptive || m == Method::kUniform || m == Method::kStratified ||
      m == Method::kJittered || m == Method::kAuto)
    return fmt::format("{} {}", MethodName(e, m), noun);
  return fmt::format("{} {}", noun, Upper(MethodName(e, m)));
}

std::string ColourName(Effect e) {
  switch (e) {
    case Effect::kAa:
      return "Red";
    case Effect::kShadows:
      return "Green";
    case Effect::kGlossy:
      return "Yellow";
    case Effect::kMotion:
      return "Cyan";
    case Effect::kDof:
      return "Orange";
  }
  return "?";
}

std::string CombinedMapCaption(Effect a, Effect b) {
  const bool blue =
      (a == Effect::kAa && b == Effect::kGlossy) || (a == Effect::kGlossy && b == Effect::kAa);
  return fmt::format("Visualization of the adaptive methods. {}: {}, {}: {}, {}: both.",
                     ColourName(a), SolelyPhrase(a), ColourName(b), SolelyPhrase(b),
                     blue ? "Blue" : "Magenta");
}

std::string SettingsSummary(const RenderSettings& settings) {
  std::vector<std::string> parts;
  for (Effect e : kAllEffects) {
    const EffectSettings& s = settings[e];
    if (s.method == Method::kBaseline) continue;
    std::string part = fmt::format("{} {} {}", EffectName(e), MethodName(e, s.method), s.rays);
    if (IsAdaptive(s.method)) part += fmt::format(" eps {}", s.eps);
    if (s.method == Method::kAuto) part += fmt::format(" target {}", settings.target_error);
    if (s.method == Method::kSqm)
      part += fmt::format(" depth {}{}", s.sqm_depth, s.sqm_reuse ? " reuse" : "");
    parts.push_back(part);
  }
  if (parts.empty()) return "all effects off";
  return fmt::format("{}", fmt::join(parts, ", "));
}

}  // namespace adaptrace
