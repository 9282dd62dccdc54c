#pragma once
// --shadows auto at one shading point and one area light (quad or triangle): the
// certificates, then statistical stopping over the light's uniform pattern
// (direct_lighting.h has the method; this is the part both light shapes share).

#include <adaptrace/adaptive/auto_method.h>
#include <adaptrace/render/direct_lighting.h>

#include <array>

namespace adaptrace {

// What the volume tests prove about the rays from a point to a light (accel/light_volume.h).
enum class LightCertificate { kNone, kLit, kBlocked };

// The certificates for the light with corners `corners` (a triangle repeats its last
// vertex), `light` its index among the accelerator's lights. The umbra test traces one ray,
// counted as a shadow ray.
LightCertificate CertifyLight(const Accelerator& accelerator, const ShadingPoint& sp,
                              const std::array<Vec3, 4>& corners, int light, PixelCounts& counts);

// The light as auto's domain: sample k is sample k of the uniform pattern, which
// `for_samples(begin, end, assume_visible, on_sample)` walks, giving each sample's sums in
// order. What a sample says about the light's share at the point is the diffuse term with
// its visibility (the estimate divides by the exact irradiance, so an unblocked sample is
// exact) plus its specular term. Certainly lit (`assume_visible`): the specular lobe's
// samples need no ray.
template <class ForSamples>
struct AutoLightDomain {
  ForSamples for_samples;
  bool assume_visible;
  Rgb diffuse;  // kd / pi * E: the diffuse share of a fully visible sample
  float area;   // the light's: the specular sums' scale
  LightSampleSums sums;
  int visible = 0, blocked = 0;

  void DrawInto(int begin, int end, BlockedMean& mean) {
    for_samples(begin, end, assume_visible, [&](const LightSampleSums& sample) {
      sums += sample;
      const bool seen = sample.visible_weight > 0;
      if (sample.total_weight > 0) (seen ? visible : blocked) += 1;
      mean.Add((seen ? diffuse : Rgb(0.0f)) + sample.specular * area);
    });
  }
  bool Gated() const { return visible > 0 && blocked > 0; }  // a penumbra
  // Samples that all agree, with no certificate that the rest of the light agrees too, show
  // no spread however thin the occluder they missed: they are charged the variance of half
  // a disagreeing sample (p = 1/2 in n + 1), at the scale of the light's share.
  float ErrorFloor(int n) const {
    if (assume_visible || Gated() || n <= 0) return 0;
    const float p = 0.5f / static_cast<float>(n + 1);
    const Rgb variance = diffuse * diffuse * (p * (1 - p) / static_cast<float>(n));
    return RelativeSquaredError(variance, visible > 0 ? diffuse : Rgb(0.0f));
  }
};

template <class ForSamples>
AutoLightDomain<ForSamples> MakeAutoLightDomain(ForSamples for_samples, bool assume_visible,
                                                const Rgb& diffuse, float area) {
  return {for_samples, assume_visible, diffuse, area, {}, 0, 0};
}

}  // namespace adaptrace
