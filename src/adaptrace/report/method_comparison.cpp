#include <adaptrace/report/method_comparison.h>
#include <adaptrace/scene/scene_file.h>
#include <adaptrace/util/errors.h>
#include <adaptrace/util/image_io.h>
#include <adaptrace/util/random.h>
#include <fmt/format.h>

namespace adaptrace {

namespace {

uint64_t HashText(const std::string& text, uint64_t hash) {
  for (unsigned char c : text) hash = HashCombine(hash, c);
  return hash;
}

// The settings as text, without what cannot change the image: the rays of an effect that
// is off, the eps of a non-adaptive method, the SQM parameters of other methods.
std::string SettingsKey(const RenderSettings& settings) {
  std::string key;
  for (Effect e : kAllEffects) {
    const EffectSettings& s = settings[e];
    key += fmt::format("{}:{}", EffectName(e), MethodName(e, s.method));
    if (s.method != Method::kBaseline) key += fmt::format(":{}", s.rays);
    if (IsAdaptive(s.method)) key += fmt::format(":{}", s.eps);
    if (s.method == Method::kSqm) key += fmt::format(":{}:{}", s.sqm_depth, s.sqm_reuse);
    key += ';';
  }
  // Independent adds nothing, so references cached before the sampler choice stay valid.
  if (settings.sampler != SampleSequence::kIndependent)
    key += fmt::format("sampler:{};", SamplerName(settings.sampler));
  // Likewise area, the light sampling before there was a choice.
  if (settings.light_sampling != LightSampling::kArea)
    key += fmt::format("light_sampling:{};", LightSamplingName(settings.light_sampling));
  if (settings.glossy_mis) key += "glossy_mis:on;";
  // The target error changes only what auto methods do.
  bool any_auto = false;
  for (Effect e : kAllEffects) any_auto = any_auto || settings[e].method == Method::kAuto;
  if (any_auto) key += fmt::format("target_error:{};", settings.target_error);
  if (any_auto) key += fmt::format("target_scope:{};", TargetScopeName(settings.target_scope));
  return key;
}

}  // namespace

RenderSettings ReferenceSettings(const RenderSettings& base, Effect effect, int rays) {
  RenderSettings settings = base;
  EffectSettings& s = settings[effect];
  s.method = effect == Effect::kAa ? Method::kStratified : Method::kUniform;
  s.rays = rays;
  return settings;
}

uint64_t ReferenceSeed(uint64_t seed) { return HashCombine(seed, 0x7265666572656e63ULL); }

std::filesystem::path ReferenceCachePath(const Scene& scene, Effect effect,
                                         const ReferenceOptions& reference,
                                         const RenderOptions& options) {
  if (reference.cache_dir.empty()) return {};
  // Everything the image depends on: the scene's content (as its file text, without the
  // name and the scene's own render section, which the image does not depend on), the
  // settings used and the seed.
  SceneDescription content = scene.description();
  content.name.clear();
  content.render = RenderSettings{};
  uint64_t hash = HashText(SceneToJson(content), 0x5eed);
  hash = HashText(SettingsKey(ReferenceSettings(options.settings, effect, reference.rays)), hash);
  hash = HashCombine(hash, ReferenceSeed(options.seed));
  return reference.cache_dir / fmt::format("reference-{:016x}.exr", hash);
}

RenderResult RenderForComparison(const Scene& scene, const RenderOptions& options,
                                 const std::string& what, ComparisonPeers* peers) {
  if (peers) return peers->Render(scene, options, what);
  RenderResult result = Render(scene, options);
  if (result.cancelled)
    throw ComparisonCancelled(fmt::format("the {} render was interrupted", what));
  return result;
}

Image ReferenceImage(const Scene& scene, Effect effect, const ReferenceOptions& reference,
                     const RenderOptions& options, bool* rendered, ComparisonPeers* peers) {
  RenderOptions reference_options = options;
  reference_options.settings = ReferenceSettings(options.settings, effect, reference.rays);
  reference_options.seed = ReferenceSeed(options.seed);
  const std::filesystem::path cached = ReferenceCachePath(scene, effect, reference, options);
  // The cache is the root's: it looks and loads, and the others follow.
  Image image;
  const auto load = [&] {
    if (cached.empty() || !std::filesystem::exists(cached)) return 0;
    image = ReadExr(cached);
    return 1;
  };
  if (peers ? peers->RootDecides(load) : load()) {
    if (rendered) *rendered = false;
    return image;
  }
  const RenderResult result = RenderForComparison(scene, reference_options, "reference", peers);
  if (rendered) *rendered = true;
  // Every process takes part in the root's step (the others' image stays empty).
  const auto save = [&] {
    image = result.film.ToImage();
    if (cached.empty()) return;
    std::filesystem::create_directories(reference.cache_dir);
    WriteExr(cached, image);
  };
  if (peers)
    peers->RootStep(save);
  else
    save();
  return image;
}

std::vector<MethodResult> CompareMethods(
    const Scene& scene, const std::vector<MethodRun>& runs, const Image& reference,
    const RenderOptions& options, const std::function<void(int, int, const std::string&)>& progress,
    ComparisonPeers* peers) {
  std::vector<MethodResult> results;
  for (size_t i = 0; i < runs.size(); ++i) {
    if (progress) progress(static_cast<int>(i), static_cast<int>(runs.size()), runs[i].label);
    RenderOptions run_options = options;
    run_options.settings = runs[i].settings;
    RenderResult rendered = RenderForComparison(scene, run_options, runs[i].label, peers);
    MethodResult result{runs[i],
                        rendered.seconds,
                        rendered.effect_seconds,
                        rendered.threads,
                        rendered.counts,
                        rendered.film.ToImage(),
                        std::move(rendered.film),
                        {},
                        0};
    if (IsRootOf(peers)) result.errors = CompareImages(result.image, reference);
    result.rays_per_pixel = static_cast<double>(result.counts.rays.total()) /
                            (static_cast<double>(result.image.width) * result.image.height);
    results.push_back(std::move(result));
  }
  return results;
}

}  // namespace adaptrace
