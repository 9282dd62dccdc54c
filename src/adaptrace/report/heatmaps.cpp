#include <adaptrace/report/heatmaps.h>
#include <adaptrace/util/image_io.h>

#include <algorithm>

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
  if (IsAdaptive(settings.method)) return counts.refined > 0;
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

}  // namespace adaptrace
