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
#include <adaptrace/report/heatmap_legend.h>
#include <adaptrace/scene/render_settings.h>
#include <adaptrace/util/image.h>

#include <optional>
#include <string_view>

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

// ----------------------------------------------------------------------------------------
// Readable maps, as `adaptrace render --heatmap` writes them. The maps above share one
// scale across methods (the compare reports put them side by side); on its own such a map
// of a method that averages 5 of 256 rays is almost black. These use the counts' own
// range instead, on a linear or a logarithmic scale, and carry a legend strip below the
// image (heatmap_legend.h) that gives the counts.
//
// Effect map: per pixel the effect's rays per point, from a dark shade of the effect's
// colour (the fewest) through the colour to a whitened one (the most); black where the
// effect has no points. Combined map: the total rays per pixel (all kinds) on the same
// kind of scale, in grey, tinted with the palette above where adaptive methods refined
// (uniform methods spend the same everywhere, so they show through the grey level only).

enum class HeatmapScale { kLinear, kLog, kAuto };
std::optional<HeatmapScale> ParseHeatmapScale(std::string_view name);  // linear, log, auto
std::string_view HeatmapScaleName(HeatmapScale scale);

// auto picks log when the largest count is at least this many times the smallest.
inline constexpr double kAutoLogRatio = 10;
// The range of counts from `low` to `high` (> 0) on `scale`.
HeatRange ChooseHeatRange(HeatmapScale scale, double low, double high);

// The display colour at t in [0, 1] of an effect's ramp: its luminance grows with t.
Rgb HeatRamp(const Rgb& colour, float t);

struct ReadableHeatmap {
  Image image;      // the map with its legend below
  HeatRange range;  // what the colours mean
};
// The range the map of `effect` uses; nothing when the effect has no points anywhere.
std::optional<HeatRange> EffectHeatRange(const Film& film, Effect effect, HeatmapScale scale);
ReadableHeatmap ReadableEffectHeatmap(const Film& film, Effect effect, HeatmapScale scale,
                                      bool overlay);
ReadableHeatmap ReadableCombinedHeatmap(const Film& film, const RenderSettings& settings,
                                        HeatmapScale scale);

// The `auto` methods' per-pixel error estimate (film.tracks_error_estimate()), as digits of
// accuracy: -log10 of the estimated relMSE (3 = 1e-3), clamped to [0, 9], on a linear
// scale over the image's own range; the brightest pixels are the least accurate. A pixel
// estimated at 0 (all samples equal) counts as 9. The legend gives the digits.
inline constexpr float kErrorMapMaxDigits = 9;
float ErrorDigits(float relmse);
ReadableHeatmap ReadableErrorHeatmap(const Film& film);

}  // namespace adaptrace
