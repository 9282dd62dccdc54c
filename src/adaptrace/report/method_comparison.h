#pragma once
// Renders one scene with several methods of one effect and measures each against a
// converged reference: the engine behind `adaptrace compare` and the quality benchmark.
//
// The reference is the scene rendered with the effect's uniform method (stratified for
// antialiasing) at `reference_rays` rays, other settings unchanged, with its own seed
// (ReferenceSeed) so its noise is independent of the runs'. It is cached as an EXR under
// `cache_dir`, keyed by a hash of the scene's content (not its name, nor its own "render"
// section: the settings actually used are hashed), those settings and the seed, and reused.

#include <adaptrace/render/renderer.h>
#include <adaptrace/report/metrics.h>
#include <adaptrace/scene/scene_description.h>

#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace adaptrace {

// Thrown when `options.cancel` stopped one of the renders of a comparison: its results are
// partial, so nothing is measured and nothing is cached.
class ComparisonCancelled : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct MethodRun {
  std::string label;  // e.g. "uniform 256", "tum eps 0.05"
  RenderSettings settings;
};

struct MethodResult {
  MethodRun run;
  double seconds = 0;
  EffectSeconds effect_seconds;  // thread time per effect (effect_timer.h)
  int threads = 0;               // threads the run used
  RenderCounts counts;
  Image image;  // linear colour, with the film's layers
  Film film;    // for heatmaps
  ImageErrors errors;
  double rays_per_pixel = 0;
};

struct ReferenceOptions {
  int rays = 4096;
  std::filesystem::path cache_dir;  // empty: no cache
};

// The settings of the reference render for `effect`.
RenderSettings ReferenceSettings(const RenderSettings& base, Effect effect, int rays);

// The seed the reference of a comparison with `seed` is rendered with.
uint64_t ReferenceSeed(uint64_t seed);

// Where ReferenceImage caches the reference (empty when `reference.cache_dir` is empty).
// `options.settings` are the base settings, as for ReferenceImage.
std::filesystem::path ReferenceCachePath(const Scene& scene, Effect effect,
                                         const ReferenceOptions& reference,
                                         const RenderOptions& options);

// Loads the cached reference or renders (and caches) it. `rendered` tells which happened.
// Throws ComparisonCancelled when the render was cancelled.
Image ReferenceImage(const Scene& scene, Effect effect, const ReferenceOptions& reference,
                     const RenderOptions& options, bool* rendered = nullptr);

// Renders each run (same seed and threads as `options`) and compares it with `reference`.
// `progress(i, n, label)` is called before run i starts. Throws ComparisonCancelled when a
// run was cancelled.
std::vector<MethodResult> CompareMethods(
    const Scene& scene, const std::vector<MethodRun>& runs, const Image& reference,
    const RenderOptions& options,
    const std::function<void(int, int, const std::string&)>& progress = {});

}  // namespace adaptrace
