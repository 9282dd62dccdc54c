#pragma once
// --glossy auto at one glossy point as auto's domain (adaptive/auto_method.h).
//
// Sample k is lobe sample k and, with MIS, light sample k beside it: the pair's sum is one
// estimate of the reflection (glossy_light_sampling.h), so pairs are what the error is
// estimated over. The gates (they only add samples, up to the gated floor):
//   emitter   a light inside the lobe (lobe_gate.h): a small bright light is a feature few
//             lobe samples can all miss
//   surfaces  lobe rays that hit different surfaces (surface_gate.h): an edge in the
//             reflection that a few rays may all miss on one side
//   agree     pairs that all agree: their spread is no evidence, since a feature that no
//             sample met leaves none (on fig7, a bright sphere at the edge of lobes that see
//             the black sky elsewhere held half the error left at --target-error 3e-6 in
//             points that stopped at the minimum with an estimate of 0)

#include <adaptrace/adaptive/auto_method.h>
#include <adaptrace/adaptive/surface_gate.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace adaptrace {

// The variance exponent of glossy auto's estimate under stratified and Sobol samples (1
// under independent ones): the lobe's integrand has the reflection's edges, and with the
// samplers' 1.5 the estimate on fig7 was about half the achieved relMSE (0.4x-0.6x at
// targets 1e-3 to 3e-6, 160x120); with 1.25 it is 1.05x-1.15x, for the same rays at equal
// error (docs/benchmarks.md, "Shadows and glossy auto at equal error").
inline constexpr float kGlossyAutoVarianceExponent = 1.25f;

// A looser target needs fewer samples before the estimate may stop a point: n samples
// that agree can miss a feature of about 1/n of the lobe, an error of about (dL / n)^2
// relative, which falls below a target T once n >= kGlossyAutoMinScale / sqrt(T). So the
// forced minimum is that (a power of two, at least kGlossyAutoFewestSamples), never above
// the nested one (kGlossyAutoMinSamples: 16 pairs, reached at T = 4e-5), and the gated
// floor stays 4 times it. On fig7 this took auto from a loosest relMSE of 3.8e-5 (at any
// target) to 1.9e-4, at 1.8x fewer rays than uniform at relMSE 1e-4 (was 1.1x,
// extrapolated), with the estimate 0.74x-1.2x of the achieved relMSE.
inline constexpr float kGlossyAutoMinScale = 0.1f;
inline constexpr int kGlossyAutoFewestSamples = 4;
inline void ScaleGlossyAutoMinimum(AutoSettings& s) {
  if (!(s.target_error > 0)) return;
  const float wanted = kGlossyAutoMinScale / std::sqrt(s.target_error);
  int n = std::min(kGlossyAutoFewestSamples, s.min_samples);
  while (n < wanted && n < s.min_samples) n *= 2;
  n = std::min(n, s.min_samples);
  s.gated_samples = std::max(n, std::min(s.gated_samples, 4 * n));
  s.min_samples = n;
}

// Whether two pair values agree: within 1e-4 of the first's largest channel, or 1e-6
// absolute (a light sample deep in the lobe's tail adds 1e-25: no evidence of anything).
inline bool GlossyValuesAgree(const Rgb& a, const Rgb& b) {
  return MaxAbsComponent(a - b) <= 1e-6f + 1e-4f * MaxAbsComponent(a);
}

// `draw(begin, end, values, keys)` gives pairs [begin, end) (at most kBatch) as values (kr
// times the pair's sum) and the hit keys of their lobe rays; `emitter_in_lobe` is the
// emitter gate.
template <class Draw>
struct GlossyAutoDomain {
  static constexpr int kBatch = 256;
  Draw draw;
  bool emitter_in_lobe;
  SurfaceGate surfaces;
  Rgb first{0.0f};
  bool agree = true;

  void DrawInto(int begin, int end, BlockedMean& mean) {
    for (int k0 = begin; k0 < end; k0 += kBatch) {
      const int k1 = std::min(end, k0 + kBatch);
      std::array<Rgb, kBatch> values;
      std::array<SurfaceKey, kBatch> keys;
      draw(k0, k1, values.data(), keys.data());
      for (int k = k0; k < k1; ++k) {
        const Rgb& v = values[k - k0];
        mean.Add(v);
        if (k == 0) first = v;
        agree = agree && GlossyValuesAgree(first, v);
        surfaces.Add(keys[k - k0]);
      }
    }
  }
  bool Gated() const { return emitter_in_lobe || surfaces.Differs() || agree; }
};

}  // namespace adaptrace
