#pragma once
// Which renders a comparison makes: the runs of `adaptrace compare` (and of each figure of
// `adaptrace figures`), their order, labels, captions and file names, from what the user
// asked for and the scene's settings.

#include <adaptrace/report/method_comparison.h>
#include <adaptrace/scene/render_settings.h>
#include <adaptrace/scene/scene_description.h>

#include <optional>
#include <string>
#include <vector>

namespace adaptrace {

enum class CompareLayout {
  kMethods,      // the methods of one effect, adaptive ones across an eps sweep (figs. 3-10)
  kCombination,  // two effects: (a) only the first, (b) only the second, (c) both, (d) the
                 // combined heatmap of (c) (figs. 11 and 12)
};

// What the user asked for; empty fields take the scene's values.
struct CompareRequest {
  std::vector<Effect> effects;       // one (methods layout) or two (combination)
  std::vector<std::string> methods;  // methods layout: names from MethodNames(effect), empty =
                                     // all but stratified/jittered; combination: one per effect
  std::vector<float> eps;            // methods layout: eps sweep of the adaptive methods
  std::optional<int> max_rays;       // N of uniform methods, the maximum of adaptive ones
  std::vector<float> target_errors;  // methods layout: target-error sweep of the auto runs
                                     // (empty: the scene's render.target_error)
};

// Whether `effect` has an `auto` method (MethodNames lists it): the default runs include
// it, and --target-error sweeps it. Effects without one simply have no auto run.
bool HasAutoMethod(Effect effect);

// "aa" -> {aa}; "aa+glossy" -> {aa, glossy}. Throws InputError naming the valid effects.
std::vector<Effect> ParseCompareEffects(const std::string& text);

struct PlannedRun {
  MethodRun run;       // label ("tum eps 0.05") and the full settings
  std::string letter;  // the paper's caption letter: "a", "b", ...
  std::string method;  // the compared effect's method name; combination: "aa tum + glossy adaptive"
  std::optional<float> eps;           // adaptive runs of the methods layout
  std::optional<float> target_error;  // auto runs of the methods layout
  int max_rays = 0;       // the compared effect's rays (combination: the first effect's)
  std::string family;     // curve of the plots: the method name (combination: the label)
  std::string caption;    // the paper's style: "TUM", "256 rays per pixel", "Only antialiasing TUM"
  std::string file_stem;  // "e-tum-eps-0.05": the run's PNG names
};

struct ComparePlan {
  CompareLayout layout = CompareLayout::kMethods;
  std::vector<Effect> effects;    // the compared effect(s)
  Effect reference_effect{};      // the effect the reference samples with its --reference-rays
  RenderSettings reference_base;  // settings the reference starts from (see ReferenceSettings)
  std::vector<PlannedRun> runs;   // in caption order: off, uniform, then adaptive methods
};

// Rays per point of the second effect of a combination's reference: it is sampled inside
// each of the pixel effect's reference rays, so a pixel averages reference_rays x this many.
inline constexpr int kCombinationReferenceInnerRays = 4;

// The runs for `request` on a scene whose settings are `scene_settings`. Throws InputError
// (starting with the flag at fault and listing the valid names) for unknown or repeated
// methods, bad eps or ray counts, and runs whose settings are invalid together.
ComparePlan PlanComparison(const RenderSettings& scene_settings, const CompareRequest& request);

// The caption letter of the run at `index`: "a" ... "z", "aa", "ab", ...
std::string CaptionLetter(size_t index);

// "stratified 1024 rays per pixel": what the plan's reference with `rays` rays is.
std::string ReferenceDescription(const ComparePlan& plan, int rays);

// The compared effects' names joined by "+" ("aa+glossy"), and their titles joined by " + "
// ("antialiasing + glossy reflection").
std::string EffectsName(const ComparePlan& plan);
std::string EffectsTitle(const ComparePlan& plan);

// Why `scene` gives `effect` nothing to sample, so that every method of it renders the same
// image (empty when it has something): no quad light for shadows, no rough reflective
// material on an object (or max_depth 0) for glossy, nothing moving (or a shutter of no
// time) for motion, a pinhole camera for dof. Decided from the description, which knows
// for certain when no point can exist; aa always has its pixels.
std::string WhyEffectHasNoPoints(const SceneDescription& scene, Effect effect);

// Throws InputError ("adaptrace: error: --effect glossy: builtin:fig5 has nothing for glossy
// reflection to sample: ...") when a compared effect of `plan` has no points in `scene`.
void CheckComparedEffectsHavePoints(const SceneDescription& scene, const ComparePlan& plan);

}  // namespace adaptrace
