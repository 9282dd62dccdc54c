#include <adaptrace/report/feature_error.h>
#include <adaptrace/scene/hard_cases.h>
#include <adaptrace/util/errors.h>
#include <adaptrace/util/vecmath.h>

#include <cmath>
#include <string_view>

namespace adaptrace {

std::optional<SceneDescription> FeaturelessTwin(const std::string& scene_source,
                                                const SceneDescription& scene) {
  constexpr std::string_view kPrefix = "builtin:";
  if (scene_source.rfind(kPrefix, 0) != 0) return std::nullopt;
  const std::string name = scene_source.substr(kPrefix.size());
  for (const HardCase& c : HardCases())
    if (c.name == name) {
      SceneDescription twin = c.make(false);
      twin.image = scene.image;
      twin.render = scene.render;
      return twin;
    }
  return std::nullopt;
}

std::vector<uint8_t> FeatureMask(const Image& reference, const Image& featureless) {
  if (reference.width != featureless.width || reference.height != featureless.height)
    throw InputError("the featureless reference has another size than the reference");
  std::vector<uint8_t> mask(reference.pixels.size(), 0);
  for (size_t i = 0; i < mask.size(); ++i) {
    const double r = Luminance(reference.pixels[i]), f = Luminance(featureless.pixels[i]);
    mask[i] = std::abs(r - f) > kFeatureThreshold * (std::abs(f) + 0.1) ? 1 : 0;
  }
  return mask;
}

FeatureErrors MeasureFeature(const Image& image, const Image& reference,
                             const FeatureReference& feature) {
  FeatureErrors errors;
  if (image.pixels.size() != reference.pixels.size() ||
      feature.featureless.pixels.size() != reference.pixels.size() ||
      feature.mask.size() != reference.pixels.size())
    return errors;
  double rel = 0, cross = 0, square = 0, signed_error = 0, total = 0;
  size_t samples = 0;
  for (size_t i = 0; i < feature.mask.size(); ++i) {
    if (!feature.mask[i]) continue;
    const Rgb x = image.pixels[i], r = reference.pixels[i], f = feature.featureless.pixels[i];
    for (int c = 0; c < 3; ++c) {
      const double xc = x[c], rc = r[c], fc = f[c];
      rel += (xc - rc) * (xc - rc) / (rc * rc + 0.01);
      cross += (xc - fc) * (rc - fc);
      square += (rc - fc) * (rc - fc);
      signed_error += xc - rc;
      total += rc;
      ++samples;
    }
  }
  if (samples == 0) return errors;
  errors.rel_mse = rel / static_cast<double>(samples);
  errors.amplitude = square > 0 ? cross / square : 0;
  errors.bias = total != 0 ? signed_error / total : 0;
  return errors;
}

}  // namespace adaptrace
