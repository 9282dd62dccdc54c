#include <adaptrace/report/captions.h>
#include <adaptrace/report/compare_plan.h>
#include <adaptrace/util/errors.h>
#include <adaptrace/util/vecmath.h>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>
#include <string_view>

namespace adaptrace {

namespace {

bool IsPixelEffect(Effect e) {
  return e == Effect::kAa || e == Effect::kMotion || e == Effect::kDof;
}

std::string FileStem(const std::string& letter, const std::string& label) {
  std::string stem = letter;
  bool dash = true;
  for (char c : label) {
    const bool keep = std::isalnum(static_cast<unsigned char>(c)) || c == '.';
    if (keep) {
      if (dash) stem += '-';
      stem += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      dash = false;
    } else {
      dash = true;
    }
  }
  return stem;
}

std::string JoinNames(const std::vector<std::string_view>& names) {
  return fmt::format("{}", fmt::join(names, ", "));
}

void CheckRays(int rays) {
  if (rays < 1 || rays > kMaxRaysPerPoint)
    throw InputError(
        fmt::format("--max: the ray count must be 1 to {}, got {}", kMaxRaysPerPoint, rays));
}

// A sweep list (--eps, --target-error): each value valid and listed once, in increasing order.
std::vector<float> SweepList(std::vector<float> list, const char* flag, bool positive) {
  for (size_t i = 0; i < list.size(); ++i) {
    if (!std::isfinite(list[i]) || list[i] < 0 || (positive && list[i] == 0))
      throw InputError(fmt::format("{}: {} must be a number {} 0, got {}", flag,
                                   positive ? "a target error (a relMSE such as 1e-4)" : "eps",
                                   positive ? ">" : ">=", list[i]));
    for (size_t j = 0; j < i; ++j)
      if (list[j] == list[i])
        throw InputError(fmt::format("{}: {} is listed twice", flag, list[i]));
  }
  std::sort(list.begin(), list.end());
  return list;
}

ComparePlan PlanMethods(const RenderSettings& scene_settings, const CompareRequest& request) {
  const Effect effect = request.effects.front();
  const EffectSettings& scene_effect = scene_settings[effect];
  const int max_rays = request.max_rays.value_or(scene_effect.rays);
  CheckRays(max_rays);

  std::vector<float> eps_list = SweepList(request.eps, "--eps", false);
  if (eps_list.empty()) eps_list.push_back(scene_effect.eps);
  std::vector<float> target_list = SweepList(request.target_errors, "--target-error", true);
  if (!request.target_errors.empty() && !HasAutoMethod(effect))
    throw InputError(fmt::format("--target-error: {} has no auto method (its methods are: {})",
                                 EffectName(effect), JoinNames(MethodNames(effect))));
  if (target_list.empty()) target_list.push_back(scene_settings.target_error);

  // The settings of a run of `method`; throws InputError when they cannot be combined.
  const auto settings_of = [&](Method method, std::optional<float> eps, std::optional<float> target,
                               const std::string& label) {
    RenderSettings settings = scene_settings;
    settings[effect].method = method;
    settings[effect].rays = max_rays;
    if (eps) settings[effect].eps = *eps;
    if (target) settings.target_error = *target;
    ValidateRenderSettings(settings, fmt::format("compare run \"{}\"", label));
    return settings;
  };
  const auto valid = [&](Method method) {
    try {
      settings_of(method, std::nullopt, std::nullopt, "");
      return true;
    } catch (const InputError&) {
      return false;
    }
  };

  // Methods in the order MethodNames lists them: off, uniform first, then adaptive ones,
  // then auto.
  const std::vector<std::string_view> names = MethodNames(effect);
  std::vector<std::string_view> chosen;
  if (request.methods.empty()) {
    for (std::string_view name : names) {
      const Method m = *ParseMethod(effect, name);
      // auto joins unless the scene's other pixel effects use a paper method it cannot be
      // combined with (asked for by name, that is an error instead).
      if (m != Method::kStratified && m != Method::kJittered && (m != Method::kAuto || valid(m)))
        chosen.push_back(name);
    }
  } else {
    std::set<std::string> seen;
    for (const std::string& name : request.methods) {
      if (!ParseMethod(effect, name))
        throw InputError(fmt::format("--methods: {} has no method \"{}\"; its methods are: {}",
                                     EffectName(effect), name, JoinNames(names)));
      if (!seen.insert(name).second)
        throw InputError(fmt::format("--methods: \"{}\" is listed twice", name));
    }
    for (std::string_view name : names)
      if (seen.count(std::string(name))) chosen.push_back(name);
  }
  const auto any = [&](auto predicate) {
    return std::any_of(chosen.begin(), chosen.end(),
                       [&](std::string_view n) { return predicate(*ParseMethod(effect, n)); });
  };
  if (!request.eps.empty() && !any([](Method m) { return IsAdaptive(m); }))
    throw InputError(fmt::format("--eps: none of the methods ({}) is adaptive", JoinNames(chosen)));
  if (!request.target_errors.empty() && !any([](Method m) { return m == Method::kAuto; }))
    throw InputError(
        fmt::format("--target-error: none of the methods ({}) is auto", JoinNames(chosen)));

  ComparePlan plan;
  plan.layout = CompareLayout::kMethods;
  plan.effects = {effect};
  plan.reference_effect = effect;
  plan.reference_base = scene_settings;
  const auto add = [&](Method method, std::string label, std::optional<float> eps,
                       std::optional<float> target) {
    PlannedRun run;
    run.run.settings = settings_of(method, eps, target, label);
    run.letter = CaptionLetter(plan.runs.size());
    run.method = std::string(MethodName(effect, method));
    run.eps = eps;
    run.target_error = target;
    run.max_rays = method == Method::kBaseline ? 0 : max_rays;
    run.family = run.method;
    run.caption = MethodCaption(effect, method, max_rays);
    if (eps && eps_list.size() > 1) run.caption += fmt::format(", \u03b5 = {}", *eps);
    if (target && target_list.size() > 1) run.caption += fmt::format(", target relMSE {}", *target);
    run.file_stem = FileStem(run.letter, label);
    run.run.label = std::move(label);
    plan.runs.push_back(std::move(run));
  };
  for (std::string_view name : chosen) {
    const Method method = *ParseMethod(effect, name);
    if (method == Method::kBaseline)
      add(method, std::string(name), std::nullopt, std::nullopt);
    else if (method == Method::kAuto)
      for (float target : target_list)
        add(method, fmt::format("{} target {}", name, target), std::nullopt, target);
    else if (!IsAdaptive(method))
      add(method, fmt::format("{} {}", name, max_rays), std::nullopt, std::nullopt);
    else
      for (float eps : eps_list)
        add(method, fmt::format("{} eps {}", name, eps), eps, std::nullopt);
  }
  return plan;
}

ComparePlan PlanCombination(const RenderSettings& scene_settings, const CompareRequest& request) {
  const Effect a = request.effects[0], b = request.effects[1];
  if (a == b)
    throw InputError(fmt::format("--effect: a combination needs two different effects, got {0}+{0}",
                                 EffectName(a)));
  if (!IsPixelEffect(a) && !IsPixelEffect(b))
    throw InputError(fmt::format(
        "--effect {}+{}: a combination needs a pixel effect (aa, motion or dof) to make its "
        "reference converge",
        EffectName(a), EffectName(b)));
  if (!request.eps.empty())
    throw InputError("--eps: a combination uses each effect's eps from the scene");
  if (!request.target_errors.empty())
    throw InputError("--target-error: a combination uses the scene's target error");

  RenderSettings both = scene_settings;
  if (!request.methods.empty()) {
    if (request.methods.size() != 2)
      throw InputError(
          fmt::format("--methods: a combination takes one method per effect ({} then {}), got {}",
                      EffectName(a), EffectName(b), request.methods.size()));
    for (int i = 0; i < 2; ++i) {
      const Effect e = request.effects[i];
      const auto method = ParseMethod(e, request.methods[i]);
      if (!method)
        throw InputError(fmt::format("--methods: {} has no method \"{}\"; its methods are: {}",
                                     EffectName(e), request.methods[i], JoinNames(MethodNames(e))));
      both[e].method = *method;
    }
  }
  for (Effect e : {a, b}) {
    if (both[e].method == Method::kBaseline)
      throw InputError(fmt::format(
          "--effect: {} is off ({}) in this scene; give the methods to combine with --methods",
          EffectName(e), MethodName(e, Method::kBaseline)));
    if (request.max_rays) {
      CheckRays(*request.max_rays);
      both[e].rays = *request.max_rays;
    }
  }

  ComparePlan plan;
  plan.layout = CompareLayout::kCombination;
  plan.effects = {a, b};
  plan.reference_effect = IsPixelEffect(a) ? a : b;
  const Effect inner = plan.reference_effect == a ? b : a;
  plan.reference_base = both;
  plan.reference_base[inner].method = Method::kUniform;
  plan.reference_base[inner].rays = kCombinationReferenceInnerRays;

  const auto phrase = [&](Effect e) {
    return fmt::format("{} {}", EffectName(e), MethodName(e, both[e].method));
  };
  const auto add = [&](RenderSettings settings, std::string label, std::string method,
                       std::string caption) {
    ValidateRenderSettings(settings, fmt::format("compare run \"{}\"", label));
    PlannedRun run;
    run.letter = CaptionLetter(plan.runs.size());
    run.method = std::move(method);
    run.max_rays = settings[a].method == Method::kBaseline ? settings[b].rays : settings[a].rays;
    run.family = label;
    run.caption = std::move(caption);
    run.file_stem = FileStem(run.letter, label);
    run.run = {std::move(label), std::move(settings)};
    plan.runs.push_back(std::move(run));
  };
  for (Effect only : {a, b}) {
    RenderSettings settings = both;
    settings[only == a ? b : a].method = Method::kBaseline;
    add(settings, "only " + phrase(only), phrase(only),
        "Only " + EffectMethodPhrase(only, both[only].method));
  }
  add(both, phrase(a) + " + " + phrase(b), phrase(a) + " + " + phrase(b),
      fmt::format("Both {} and {}", EffectMethodPhrase(a, both[a].method),
                  EffectMethodPhrase(b, both[b].method)));
  return plan;
}

}  // namespace

bool HasAutoMethod(Effect effect) { return ParseMethod(effect, "auto").has_value(); }

std::vector<Effect> ParseCompareEffects(const std::string& text) {
  std::vector<std::string> known;
  for (Effect e : kAllEffects) known.emplace_back(EffectName(e));
  std::vector<Effect> effects;
  size_t start = 0;
  while (true) {
    const size_t plus = text.find('+', start);
    const std::string name = text.substr(start, plus == std::string::npos ? plus : plus - start);
    const auto effect = FindEffect(name);
    if (!effect)
      throw InputError(fmt::format(
          "--effect: unknown effect \"{}\"; effects are: {} (or two joined by +, e.g. aa+glossy)",
          name, fmt::join(known, ", ")));
    effects.push_back(*effect);
    if (plus == std::string::npos) break;
    start = plus + 1;
  }
  if (effects.size() > 2)
    throw InputError(fmt::format("--effect: at most two effects can be combined, got {}", text));
  return effects;
}

ComparePlan PlanComparison(const RenderSettings& scene_settings, const CompareRequest& request) {
  if (request.effects.empty() || request.effects.size() > 2)
    throw InputError("--effect: give one effect, or two joined by +");
  return request.effects.size() == 1 ? PlanMethods(scene_settings, request)
                                     : PlanCombination(scene_settings, request);
}

std::string CaptionLetter(size_t index) {
  std::string letter;
  do {
    letter.insert(letter.begin(), static_cast<char>('a' + index % 26));
    index /= 26;
  } while (index-- > 0);
  return letter;
}

std::string ReferenceDescription(const ComparePlan& plan, int rays) {
  const Effect e = plan.reference_effect;
  std::string text =
      fmt::format("{} {} {}", e == Effect::kAa ? "stratified" : "uniform", rays, RaysPhrase(e));
  if (plan.layout == CompareLayout::kCombination) {
    const Effect inner = plan.effects[0] == e ? plan.effects[1] : plan.effects[0];
    text +=
        fmt::format(", each with {} uniform {}", kCombinationReferenceInnerRays, RaysPhrase(inner));
  }
  return text;
}

std::string EffectsName(const ComparePlan& plan) {
  std::vector<std::string_view> names;
  for (Effect e : plan.effects) names.push_back(EffectName(e));
  return fmt::format("{}", fmt::join(names, "+"));
}

std::string EffectsTitle(const ComparePlan& plan) {
  std::vector<std::string> names;
  for (Effect e : plan.effects) names.push_back(EffectTitle(e));
  return fmt::format("{}", fmt::join(names, " + "));
}

namespace {

bool Moves(const Vec3& velocity) { return velocity.x != 0 || velocity.y != 0 || velocity.z != 0; }

// The materials some shape uses (materials no shape names make no points).
std::vector<bool> UsedMaterials(const SceneDescription& scene) {
  std::vector<bool> used(scene.materials.size(), false);
  const auto use = [&](int material) {
    if (material >= 0 && static_cast<size_t>(material) < used.size()) used[material] = true;
  };
  for (const Sphere& s : scene.spheres) use(s.material);
  for (const Quad& q : scene.quads) use(q.material);
  for (const TriangleMesh& m : scene.meshes) use(m.material);
  return used;
}

}  // namespace

std::string WhyEffectHasNoPoints(const SceneDescription& scene, Effect effect) {
  switch (effect) {
    case Effect::kAa:
      return "";  // every pixel is a point
    case Effect::kShadows:
      if (scene.quad_lights.empty() && scene.triangle_lights.empty() && !scene.environment)
        return "it has no quad light, triangle light or environment (soft shadows come from "
               "those; point, spot and directional lights cast hard shadows only)";
      return "";
    case Effect::kGlossy: {
      if (scene.max_depth < 1) return "its max_depth is 0, so nothing is reflected";
      const std::vector<bool> used = UsedMaterials(scene);
      for (size_t i = 0; i < scene.materials.size(); ++i) {
        const Material& m = scene.materials[i];
        if (used[i] && m.roughness > 0 && MaxComponent(m.reflective) > 0 &&
            !(MaxComponent(m.transmissive) > 0))
          return "";
      }
      return "no object has a rough reflective material (reflective > 0 and roughness > 0, "
             "not transmissive)";
    }
    case Effect::kMotion: {
      if (scene.camera.shutter_close == scene.camera.shutter_open)
        return "its shutter opens and closes at the same time";
      const bool moving = std::any_of(scene.spheres.begin(), scene.spheres.end(),
                                      [](const Sphere& s) { return Moves(s.velocity); }) ||
                          std::any_of(scene.quads.begin(), scene.quads.end(),
                                      [](const Quad& q) { return Moves(q.velocity); }) ||
                          std::any_of(scene.meshes.begin(), scene.meshes.end(),
                                      [](const TriangleMesh& m) { return Moves(m.velocity); });
      return moving ? "" : "no object moves (every velocity is 0)";
    }
    case Effect::kDof:
      return scene.camera.aperture_radius > 0 ? "" : "its camera is a pinhole (aperture 0)";
  }
  return "";
}

void CheckComparedEffectsHavePoints(const SceneDescription& scene, const ComparePlan& plan) {
  for (Effect e : plan.effects) {
    const std::string why = WhyEffectHasNoPoints(scene, e);
    if (!why.empty())
      // main prints an InputError without a location as it is: the prefix is the message's.
      throw InputError(fmt::format(
          "adaptrace: error: --effect {}: {} has nothing for {} to sample: {}; every run would "
          "render the same image, so there is nothing to compare",
          EffectsName(plan), scene.name, EffectTitle(e), why));
  }
}

}  // namespace adaptrace
