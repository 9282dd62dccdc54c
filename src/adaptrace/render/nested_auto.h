#pragma once
// The `auto` methods of the nested domains (a shading point's light, a glossy point's lobe):
// the per-point target that keeps the pixel's error at --target-error.
//
// A pixel averages n camera samples, each with its own shading points, so a point's error
// reaches the pixel divided by n: a point may stop at relMSE n times the pixel's target
// (relative to its own value, which the pixel's value is at least, so the pixel's share is
// conservative). When the pixel domain is `auto` too, its own estimate already sees the
// nested noise; nested points then take half the budget, so that neither forces the other
// to oversample.

#include <adaptrace/adaptive/auto_method.h>
#include <adaptrace/scene/render_settings.h>

namespace adaptrace {

// A glossy point's forced minimum (rays; with MIS half lobe, half light samples). A lobe sees
// the whole scene in its reflection, and a few samples agree too often across a small
// feature there: on fig7 at --target-error 1e-5, a minimum of 16 reached a relMSE of 1.2e-5
// with an estimate 5x too low, a minimum of 64 reached 2.8e-6 with an estimate within 1.5x,
// for 17% more rays. With the gate on pairs that all agree (render/glossy_auto.h), 32 is as
// safe and needs 1.25x fewer rays than 64 at equal error (relMSE 1e-5); 16 still stops
// points whose 8 pairs disagree a little, with estimates 10x too low (docs/benchmarks.md,
// "Shadows and glossy auto at equal error").
inline constexpr int kGlossyAutoMinSamples = 32;

// The fewest camera samples a pixel averages under `settings`: 1 without pixel effects, N
// for uniform ones, the test's samples for the paper's adaptive pixel methods, the forced
// minimum for auto.
int FewestCameraSamples(const RenderSettings& settings);

// The stopping settings of a nested effect (`effect` is shadows or glossy, method auto): its
// forced minimum, its rays as the maximum, the per-point target.
AutoSettings NestedAutoSettings(const RenderSettings& settings, Effect effect);

}  // namespace adaptrace
