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

// The other processes a comparison's renders are shared with (distributed/shared_comparison.h
// implements it over MPI; null: one process). Every process walks the same plan and makes
// each render of it together, as one shared render; the root alone measures the images and
// reads and writes files, and says what it found (RootDecides) where the plan depends on it.
class ComparisonPeers {
 public:
  virtual ~ComparisonPeers() = default;
  virtual bool root() const = 0;
  virtual int processes() const = 0;
  // One render of the plan with every process (all call it, in the same order, with the same
  // options). The root's result is whole; the others' hold only their tiles. Throws
  // ComparisonCancelled on every process when some process was interrupted before or during
  // it, or the root's image is partial; `what` names the render in that message.
  virtual RenderResult Render(const Scene& scene, const RenderOptions& options,
                              const std::string& what) = 0;
  // Runs `decide` on the root alone and returns its answer (>= 0) on every process. When it
  // throws on the root, the root rethrows and the other processes throw too (the root reports
  // it; they exit non-zero without a word).
  virtual int RootDecides(const std::function<int()>& decide) = 0;
  void RootStep(const std::function<void()>& step) {
    RootDecides([&] {
      step();
      return 0;
    });
  }
  // This process failed outside the calls above (the command's handler, before it rethrows):
  // the root tells the others at their next step; elsewhere, or in the middle of a render,
  // the job ends (MPI_Abort) with `message`. Nothing once the failure was agreed on.
  virtual void Abandon(const std::string& message) = 0;
  // The last step: the processes part. Call it after the last render and root step.
  virtual void Finish() = 0;
};

// The root's own view: true for one process.
inline bool IsRootOf(const ComparisonPeers* peers) { return !peers || peers->root(); }

// Renders `options` alone or with `peers`; throws ComparisonCancelled (naming `what`) when
// the render was interrupted.
RenderResult RenderForComparison(const Scene& scene, const RenderOptions& options,
                                 const std::string& what, ComparisonPeers* peers);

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
// Throws ComparisonCancelled when the render was cancelled. With `peers` the root decides
// whether the cache has it (and loads and writes it); the image is empty on the others.
Image ReferenceImage(const Scene& scene, Effect effect, const ReferenceOptions& reference,
                     const RenderOptions& options, bool* rendered = nullptr,
                     ComparisonPeers* peers = nullptr);

// Renders each run (same seed and threads as `options`) and compares it with `reference`.
// `progress(i, n, label)` is called before run i starts. Throws ComparisonCancelled when a
// run was cancelled. With `peers` only the root measures (the others' errors stay zero).
std::vector<MethodResult> CompareMethods(
    const Scene& scene, const std::vector<MethodRun>& runs, const Image& reference,
    const RenderOptions& options,
    const std::function<void(int, int, const std::string&)>& progress = {},
    ComparisonPeers* peers = nullptr);

}  // namespace adaptrace
