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

namespace adaptrace {

// The variance exponent of glossy auto's estimate under stratified and Sobol samples (1
// under independent ones): the lobe's integrand has the reflection's edges, and with the
// samplers' 1.5 the estimate on fig7 was about half the achieved relMSE (0.4x-0.6x at
// targets 1e-3 to 3e-6, 160x120); with 1.25 it is 1.05x-1.15x, for the same rays at equal
// error (docs/benchmarks.md, "Shadows and glossy auto at equal error").
inline constexpr float kGlossyAutoVarianceExponent = 1.25f;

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
