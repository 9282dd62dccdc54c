#pragma once
// Pictures of where the rays went (the paper's figures 4, 6, 9, 10, 11d and 12d), made from
// the film's exact per-pixel counts.
//
// Heat of an effect at a pixel = (its rays / its points there) / the effect's configured
// ray count ("rays": N, or the maximum of an adaptive method), clamped to 1: maps of
// different methods share one scale. Points with more rays than that (SQM without reuse,
// FUM's extra centre ray, the corner and test rays) saturate.
//
// Colours: antialiasing red, soft shadows green, glossy yellow, motion blur cyan, depth of
// field orange. Combined map (which effects spent extra rays on a pixel): one effect = its
// colour; antialiasing + glossy = blue (as the paper's figure 11d); any other pair =
// magenta; three or more = white; none = black. "Extra rays": an adaptive method's test
// asked for more at some point of the pixel, or a uniform method shot more than one ray
// per point.

#include <adaptrace/render/film.h>
#include <adaptrace/scene/render_settings.h>
#include <adaptrace/util/image.h>

namespace adaptrace {

Rgb EffectColour(Effect effect);

// Heat in [0, 1] of `effect` at (x, y); 0 where the film does not track the effect.
float EffectHeat(const Film& film, Effect effect, const EffectSettings& settings, int x, int y);

// The plain map: black to the effect's colour. Values are display (sRGB-encoded) colours
// turned linear, so WritePng shows them as designed.
Image EffectHeatmap(const Film& film, Effect effect, const EffectSettings& settings);
// The map over a greyscale copy of the render, as the paper shows it.
Image EffectHeatmapOverlay(const Film& film, Effect effect, const EffectSettings& settings);
// Which effects spent extra rays on each pixel, over the greyscale render.
Image CombinedHeatmap(const Film& film, const RenderSettings& settings);

// Whether `effect` spent extra rays on pixel (x, y), as the combined map shows it.
bool SpentExtraRays(const Film& film, Effect effect, const EffectSettings& settings, int x, int y);

}  // namespace adaptrace
