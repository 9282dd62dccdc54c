#include <adaptrace/scene/scene_file_reader.h>
#include <fmt/format.h>

namespace adaptrace::scene_file {

bool HasAdaptiveMethod(Effect effect) {
  for (std::string_view name : MethodNames(effect)) {
    if (IsAdaptive(*ParseMethod(effect, name))) return true;
  }
  return false;
}

bool HasSqm(Effect effect) { return ParseMethod(effect, "sqm").has_value(); }

namespace {

std::vector<std::string_view> EffectKeys(Effect effect) {
  std::vector<std::string_view> keys = {"method", "rays"};
  if (HasAdaptiveMethod(effect)) keys.push_back("eps");
  if (HasSqm(effect)) keys.insert(keys.end(), {"sqm_depth", "sqm_reuse"});
  return keys;
}

// "aa and shadows": the effects for which `has` holds, for messages.
template <typename Predicate>
std::string EffectsWhere(Predicate has) {
  std::vector<std::string_view> names;
  for (Effect effect : kAllEffects) {
    if (has(effect)) names.push_back(EffectName(effect));
  }
  std::string text;
  for (size_t i = 0; i < names.size(); ++i) {
    text += (i == 0 ? "" : i + 1 == names.size() ? " and " : ", ") + std::string(names[i]);
  }
  return text;
}

std::string QuotedList(const std::vector<std::string_view>& words) {
  std::string list;
  for (std::string_view word : words) list += (list.empty() ? "" : ", ") + Quoted(word);
  return list;
}

Method ReadMethod(const LocatedValue& value, Effect effect) {
  const std::string_view effect_name = EffectName(effect);
  const std::string& name = ExpectString(value, fmt::format("{} \"method\"", effect_name));
  if (const std::optional<Method> method = ParseMethod(effect, name)) return *method;
  const std::vector<std::string_view> names = MethodNames(effect);
  // A method of another effect ("tpm" for aa) says more than the closest spelling.
  std::string hint = EffectsWhere(
      [&](Effect other) { return other != effect && ParseMethod(other, name).has_value(); });
  if (!hint.empty()) {
    hint = fmt::format(" ({} is a {} method)", Quoted(name), hint);
  } else if (const std::string_view closest = ClosestMatch(name, names); !closest.empty()) {
    hint = fmt::format(" (did you mean {}?)", Quoted(closest));
  }
  value.Fail(fmt::format("unknown {} method {}{}; {} methods are {}", effect_name, Quoted(name),
                         hint, effect_name, QuotedList(names)));
}

void ReadEffect(const LocatedValue& value, Effect effect, EffectSettings& settings) {
  const std::string_view name = EffectName(effect);
  const std::string context = fmt::format("render.{}", name);
  ExpectObject(value, context);
  // Keys that exist, but not for this effect, get a reason rather than "unknown key".
  for (const LocatedMember& member : value.members()) {
    if ((member.key == "sqm_depth" || member.key == "sqm_reuse") && !HasSqm(effect)) {
      member.FailAtKey(fmt::format("{} does not apply to {}: it has no SQM method (only {} do)",
                                   Quoted(member.key), name, EffectsWhere(HasSqm)));
    }
    if (member.key == "eps" && !HasAdaptiveMethod(effect)) {
      member.FailAtKey(fmt::format(
          "\"eps\" does not apply to {}: it has no adaptive method, so nothing to threshold",
          name));
    }
  }
  const CheckedObject object(value, context, EffectKeys(effect));
  const auto what = [&](std::string_view key) { return fmt::format("{} {}", name, Quoted(key)); };
  if (const LocatedValue* method = object.Optional("method")) {
    settings.method = ReadMethod(*method, effect);
  }
  if (const LocatedValue* rays = object.Optional("rays")) {
    settings.rays = int(ReadInteger(*rays, what("rays"), 1, kMaxRaysPerPoint));
  }
  if (const LocatedValue* eps = object.Optional("eps")) {
    settings.eps = ReadNonNegativeFloat(*eps, what("eps"));
  }
  if (const LocatedValue* depth = object.Optional("sqm_depth")) {
    settings.sqm_depth = int(ReadInteger(*depth, what("sqm_depth"), 0, 8));
  }
  if (const LocatedValue* reuse = object.Optional("sqm_reuse")) {
    settings.sqm_reuse = ExpectBoolean(*reuse, what("sqm_reuse"));
  }
  // The rules the CLI flags obey too, should they ever say more than the checks above.
  try {
    ValidateEffectSettings(effect, settings, context);
  } catch (const InputError& error) {
    value.Fail(error.what());
  }
}

bool Later(TextPosition a, TextPosition b) {
  return a.line != b.line ? a.line > b.line : a.column > b.column;
}

}  // namespace

namespace {
// The render key `key` naming one of a few choices, read by `parse`; an unknown name fails
// as "unknown WHAT NAME; CHOICES".
template <class Parse>
auto ReadName(const LocatedValue& value, std::string_view key, std::string_view what,
              std::string_view choices, Parse&& parse) {
  const std::string& name = ExpectString(value, fmt::format("render \"{}\"", key));
  const auto parsed = parse(name);
  if (!parsed) value.Fail(fmt::format("unknown {} {}; {}", what, Quoted(name), choices));
  return *parsed;
}
}  // namespace

void ReadRender(const LocatedValue& value, SceneReader& reader) {
  ExpectObject(value, "\"render\"");
  std::vector<std::string_view> effects;
  for (Effect effect : kAllEffects) effects.push_back(EffectName(effect));
  effects.push_back("sampler");
  effects.push_back("light_sampling");
  effects.push_back("glossy_mis");
  effects.push_back("target_error");
  effects.push_back("target_scope");
  const CheckedObject object(value, "render", effects);
  RenderSettings& render = reader.scene().render;
  if (const LocatedValue* sampler = object.Optional("sampler"))
    render.sampler =
        ReadName(*sampler, "sampler", "sampler",
                 "samplers are \"independent\", \"stratified\", \"sobol\"", ParseSampler);
  if (const LocatedValue* sampling = object.Optional("light_sampling"))
    render.light_sampling =
        ReadName(*sampling, "light_sampling", "light sampling",
                 "light samplings are \"area\", \"solid-angle\"", ParseLightSampling);
  if (const LocatedValue* mis = object.Optional("glossy_mis"))
    render.glossy_mis = ExpectBoolean(*mis, "render \"glossy_mis\"");
  if (const LocatedValue* target = object.Optional("target_error")) {
    render.target_error = ReadPositiveFloat(*target, "render \"target_error\"");
  }
  if (const LocatedValue* scope = object.Optional("target_scope"))
    render.target_scope = ReadName(*scope, "target_scope", "target scope",
                                   "target scopes are \"image\", \"pixel\"", ParseTargetScope);
  for (Effect effect : kAllEffects) {
    if (const LocatedValue* settings = object.Optional(EffectName(effect))) {
      ReadEffect(*settings, effect, render[effect]);
    }
  }
  // Rules between effects (two adaptive methods deciding the same camera rays): blame the
  // adaptive method given last in the file, the one that broke the rule.
  try {
    ValidateRenderSettings(render, "render");
  } catch (const InputError& error) {
    const LocatedValue* culprit = &value;
    for (Effect effect : kAllEffects) {
      const LocatedValue* given = object.Optional(EffectName(effect));
      const LocatedValue* method = given ? given->Find("method") : nullptr;
      if (!method || !IsAdaptive(render[effect].method)) continue;
      if (culprit == &value || Later(method->position(), culprit->position())) culprit = method;
    }
    culprit->Fail(error.what());
  }
}

}  // namespace adaptrace::scene_file
