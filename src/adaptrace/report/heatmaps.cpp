#include <adaptrace/report/heatmaps.h>
#include <adaptrace/util/image_io.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace adaptrace {

namespace {

// Display-space colour -> the linear value WritePng turns back into it.
Rgb DisplayToLinear(const Rgb& c) {
  return {SrgbToLinear(c.x), SrgbToLinear(c.y), SrgbToLinear(c.z)};
}

// The render as display grey, dimmed so the heat colours stand out over it.
float DisplayGrey(const Film& film, int x, int y) {
  const float luminance = std::clamp(Luminance(film.colour(x, y)), 0.0f, 1.0f);
  return 0.6f * LinearToSrgb(luminance);
}

template <class PixelColour>
Image MakeImage(const Film& film, PixelColour display_colour) {
  Image image(film.width(), film.height());
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) image.at(x, y) = DisplayToLinear(display_colour(x, y));
  return image;
}

}  // namespace

Rgb EffectColour(Effect effect) {
  switch (effect) {
    case Effect::kAa:
      return {1, 0, 0};
    case Effect::kShadows:
      return {0, 1, 0};
    case Effect::kGlossy:
      return {1, 1, 0};
    case Effect::kMotion:
      return {0, 1, 1};
    case Effect::kDof:
      return {1, 0.5f, 0};
  }
  return Rgb(1.0f);
}

float EffectHeat(const Film& film, Effect effect, const EffectSettings& settings, int x, int y) {
  if (!film.tracks(effect)) return 0;
  const auto& counts = film.effect(effect, x, y);
  if (counts.points == 0) return 0;
  const float mean = static_cast<float>(counts.rays) / static_cast<float>(counts.points);
  return std::min(1.0f, mean / static_cast<float>(std::max(1, settings.rays)));
}

bool SpentExtraRays(const Film& film, Effect effect, const EffectSettings& settings, int x, int y) {
  if (!film.tracks(effect)) return false;
  const auto& counts = film.effect(effect, x, y);
  if (IsAdaptive(settings.method) || settings.method == Method::kAuto) return counts.refined > 0;
  return counts.points > 0 && counts.rays > counts.points;
}

Image EffectHeatmap(const Film& film, Effect effect, const EffectSettings& settings) {
  const Rgb colour = EffectColour(effect);
  return MakeImage(film,
                   [&](int x, int y) { return colour * EffectHeat(film, effect, settings, x, y); });
}

Image EffectHeatmapOverlay(const Film& film, Effect effect, const EffectSettings& settings) {
  const Rgb colour = EffectColour(effect);
  return MakeImage(film, [&](int x, int y) {
    const float heat = EffectHeat(film, effect, settings, x, y);
    return Lerp(heat, Rgb(DisplayGrey(film, x, y)), colour);
  });
}

Image CombinedHeatmap(const Film& film, const RenderSettings& settings) {
  return MakeImage(film, [&](int x, int y) {
    int count = 0;
    Effect single = Effect::kAa;
    bool aa = false, glossy = false;
    for (Effect e : kAllEffects) {
      if (!SpentExtraRays(film, e, settings[e], x, y)) continue;
      ++count;
      single = e;
      aa |= e == Effect::kAa;
      glossy |= e == Effect::kGlossy;
    }
    if (count == 0) return Rgb(DisplayGrey(film, x, y));
    if (count == 1) return EffectColour(single);
    if (count == 2) return aa && glossy ? Rgb(0, 0, 1) : Rgb(1, 0, 1);
    return Rgb(1.0f);
  });
}

// ----------------------------------------------------------------------------------------
// Readable maps.

namespace {

constexpr std::array<std::string_view, 3> kScaleNames = {"linear", "log", "auto"};

float MeanRaysPerPoint(const BasicEffectCounts<uint32_t>& counts) {
  return static_cast<float>(counts.rays) / static_cast<float>(counts.points);
}

// The smallest and largest of `value(x, y)` over the pixels where it is > 0.
template <class Value>
std::optional<std::pair<double, double>> PositiveExtent(const Film& film, Value value) {
  double low = std::numeric_limits<double>::infinity(), high = 0;
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x)
      if (const double v = value(x, y); v > 0) low = std::min(low, v), high = std::max(high, v);
  if (high == 0) return std::nullopt;
  return std::pair{low, high};
}

// The grey ramp of the combined map, tinted by `tint`.
Rgb TintedGrey(const Rgb& tint, float t) { return tint * (0.15f + 0.85f * t); }

// Which adaptive methods refined at the pixel, as the palette colour; white for none.
Rgb RefinedTint(const Film& film, const RenderSettings& settings, int x, int y) {
  int count = 0;
  Effect single = Effect::kAa;
  bool aa = false, glossy = false;
  for (Effect e : kAllEffects) {
    const bool adaptive = IsAdaptive(settings[e].method) || settings[e].method == Method::kAuto;
    if (!adaptive || !SpentExtraRays(film, e, settings[e], x, y)) continue;
    ++count;
    single = e;
    aa |= e == Effect::kAa;
    glossy |= e == Effect::kGlossy;
  }
  if (count == 0) return Rgb(1.0f);
  if (count == 1) return EffectColour(single);
  if (count == 2) return aa && glossy ? Rgb(0.3f, 0.45f, 1) : Rgb(1, 0.2f, 1);
  return Rgb(1.0f, 0.85f, 0.7f);
}

}  // namespace

std::optional<HeatmapScale> ParseHeatmapScale(std::string_view name) {
  for (size_t i = 0; i < kScaleNames.size(); ++i)
    if (name == kScaleNames[i]) return static_cast<HeatmapScale>(i);
  return std::nullopt;
}

std::string_view HeatmapScaleName(HeatmapScale scale) {
  return kScaleNames[static_cast<size_t>(scale)];
}

HeatRange ChooseHeatRange(HeatmapScale scale, double low, double high) {
  const bool log =
      scale == HeatmapScale::kLog || (scale == HeatmapScale::kAuto && high >= kAutoLogRatio * low);
  return {log && high > low, low, high};
}

Rgb HeatRamp(const Rgb& colour, float t) {
  // Dark shade -> the colour over the first three quarters, then towards white.
  constexpr float kKnee = 0.75f;
  if (t <= kKnee) return colour * (0.2f + 0.8f * t / kKnee);
  return Lerp(0.6f * (t - kKnee) / (1 - kKnee), colour, Rgb(1.0f));
}

std::optional<HeatRange> EffectHeatRange(const Film& film, Effect effect, HeatmapScale scale) {
  if (!film.tracks(effect)) return std::nullopt;
  const auto extent = PositiveExtent(film, [&](int x, int y) {
    const auto& c = film.effect(effect, x, y);
    return c.points ? static_cast<double>(MeanRaysPerPoint(c)) : 0.0;
  });
  if (!extent) return std::nullopt;
  return ChooseHeatRange(scale, extent->first, extent->second);
}

ReadableHeatmap ReadableEffectHeatmap(const Film& film, Effect effect, HeatmapScale scale,
                                      bool overlay) {
  const Rgb colour = EffectColour(effect);
  // No points anywhere: an empty map, its legend a single "0".
  const HeatRange range = EffectHeatRange(film, effect, scale).value_or(HeatRange{false, 0, 0});
  const Image map = MakeImage(film, [&](int x, int y) {
    const Rgb grey(DisplayGrey(film, x, y));
    const auto& c = film.tracks(effect) ? film.effect(effect, x, y) : BasicEffectCounts<uint32_t>{};
    if (c.points == 0) return overlay ? grey : Rgb(0.0f);
    const float t = range(MeanRaysPerPoint(c));
    return overlay ? Lerp(0.35f + 0.65f * t, grey, HeatRamp(colour, t)) : HeatRamp(colour, t);
  });
  return {WithLegend(map, range, [&](float t) { return HeatRamp(colour, t); }), range};
}

ReadableHeatmap ReadableCombinedHeatmap(const Film& film, const RenderSettings& settings,
                                        HeatmapScale scale) {
  const auto total = [&](int x, int y) { return static_cast<double>(film.rays(x, y).total()); };
  const auto extent = PositiveExtent(film, total);
  const HeatRange range =
      extent ? ChooseHeatRange(scale, extent->first, extent->second) : HeatRange{false, 0, 0};
  const Image map = MakeImage(film, [&](int x, int y) {
    if (total(x, y) == 0) return Rgb(0.0f);
    return TintedGrey(RefinedTint(film, settings, x, y), range(total(x, y)));
  });
  return {WithLegend(map, range, [](float t) { return TintedGrey(Rgb(1.0f), t); }), range};
}

float ErrorDigits(float relmse) {
  if (!(relmse > 0)) return kErrorMapMaxDigits;
  return std::clamp(-std::log10(relmse), 0.0f, kErrorMapMaxDigits);
}

ReadableHeatmap ReadableErrorHeatmap(const Film& film) {
  const Rgb colour(0.65f, 0.35f, 1.0f);  // violet: no effect's colour
  double low = kErrorMapMaxDigits, high = 0;
  if (film.tracks_error_estimate())
    for (int y = 0; y < film.height(); ++y)
      for (int x = 0; x < film.width(); ++x) {
        const double d = ErrorDigits(film.error_estimate(x, y));
        low = std::min(low, d), high = std::max(high, d);
      }
  const HeatRange range = high >= low ? HeatRange{false, low, high} : HeatRange{false, 0, 0};
  // More digits = less error = darker.
  const auto ramp = [&](float t) { return HeatRamp(colour, 1.0f - t); };
  const Image map = MakeImage(film, [&](int x, int y) {
    if (!film.tracks_error_estimate()) return Rgb(0.0f);
    return ramp(range(ErrorDigits(film.error_estimate(x, y))));
  });
  return {WithLegend(map, range, ramp), range};
}

}  // namespace adaptrace
