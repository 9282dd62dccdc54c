#pragma once
// In-feature error of the hard-case scenes (scene/hard_cases.h): each has a featureless twin,
// the same scene without its feature (a wire grid, a fast small ball, a glint, a grating).
// The twin's reference F beside the scene's reference R marks the feature's pixels, where
// |lum(R) - lum(F)| > kFeatureThreshold * (lum(F) + 0.1) (well above the noise of two
// converged references; the 0.1 plays the part of relMSE's 0.01 under the square). For a
// render x of the scene, over those pixels and their channels:
//   relMSE     mean of (x - R)^2 / (R^2 + 0.01), as the whole image's
//   amplitude  the least-squares a in x - F = a (R - F): sum (x-F)(R-F) / sum (R-F)^2;
//              1 keeps the whole feature, 0 loses it (renders it as if it were not there)
//   bias       sum (x - R) / sum R: the mean signed error inside, relative

#include <adaptrace/scene/scene_description.h>
#include <adaptrace/util/image.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace adaptrace {

inline constexpr double kFeatureThreshold = 0.05;

// The featureless twin of `scene_source` when it is "builtin:NAME" of a hard case, with
// `scene`'s image size and render settings (so it renders as the compared scene does), or
// nothing for every other scene.
std::optional<SceneDescription> FeaturelessTwin(const std::string& scene_source,
                                                const SceneDescription& scene);

struct FeatureReference {
  std::string twin;           // "builtin:wires-featureless"; empty: the scene has no feature
  Image featureless;          // the twin's reference
  std::vector<uint8_t> mask;  // 1 on the feature's pixels, row-major
  size_t pixels = 0;          // how many
  double seconds = 0;         // to render or load the twin's reference
  bool cached = false;
  bool present() const { return !twin.empty(); }
};

// The feature's pixels: where `reference` and `featureless` differ by more than the threshold.
std::vector<uint8_t> FeatureMask(const Image& reference, const Image& featureless);

struct FeatureErrors {
  double rel_mse = 0, amplitude = 0, bias = 0;
};

// `image` measured inside the feature (see above); zeros when the mask is empty.
FeatureErrors MeasureFeature(const Image& image, const Image& reference,
                             const FeatureReference& feature);

}  // namespace adaptrace
