#include <adaptrace/render/nested_auto.h>
#include <adaptrace/render/pixel_estimator.h>
#include <adaptrace/render/pixel_sampler.h>

#include <algorithm>

namespace adaptrace {

int FewestCameraSamples(const RenderSettings& settings) {
  const PixelSampler sampler(settings);
  if (UsesPixelAuto(settings)) return std::min(kAutoMinSamples, sampler.samples_per_pixel());
  if (IsAdaptive(settings.aa.method) || IsAdaptive(settings.motion.method))
    return std::min(4, sampler.samples_per_pixel());  // SQM's quadrants, FUM/TUM's probes
  return sampler.samples_per_pixel();
}

AutoSettings NestedAutoSettings(const RenderSettings& settings, Effect effect) {
  const EffectSettings& e = settings[effect];
  const StoppingSchedule schedule(
      effect == Effect::kGlossy ? kGlossyAutoMinSamples : kAutoMinSamples, e.rays);
  AutoSettings s;
  s.min_samples = schedule.first();
  s.max_samples = schedule.max();
  s.gated_samples = std::min(schedule.max(), 4 * schedule.first());
  s.variance_exponent = VarianceExponentOf(settings.sampler != SampleSequence::kIndependent);
  const float share = UsesPixelAuto(settings) ? 0.5f : 1.0f;
  s.target_error =
      settings.target_error * static_cast<float>(FewestCameraSamples(settings)) * share;
  return s;
}

}  // namespace adaptrace
