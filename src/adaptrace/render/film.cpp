#include <adaptrace/render/film.h>
#include <adaptrace/util/errors.h>
#include <fmt/format.h>

#include <algorithm>

namespace adaptrace {

void CheckImageSize(int width, int height, const std::string& what) {
  if (width <= 0 || height <= 0)
    throw InputError(
        fmt::format("{}: image size must be positive, got {}x{}", what, width, height));
  if (width > kMaxImageSide || height > kMaxImageSide || int64_t{width} * height > kMaxImagePixels)
    throw InputError(
        fmt::format("{}: image size {}x{} is too large (at most {} per side and {} pixels)", what,
                    width, height, kMaxImageSide, kMaxImagePixels));
  // Whether the buffers fit in memory is memory_budget.h's question (CheckMemory).
}

Film::Film(int width, int height, std::array<bool, kEffectCount> tracked)
    : width_(width),
      height_(height),
      size_(static_cast<size_t>(width) * height),
      colour_(size_),
      rays_(size_) {
  for (int i = 0; i < kEffectCount; ++i)
    if (tracked[i]) effects_[i].resize(size_);
}

double Film::MeanErrorEstimate() const {
  double sum = 0;
  for (float e : error_estimate_) sum += e;
  return error_estimate_.empty() ? 0.0 : sum / static_cast<double>(error_estimate_.size());
}

PixelCounts Film::Counts(int x, int y) const {
  PixelCounts counts;
  const size_t i = Index(x, y);
  counts.rays = rays_[i];
  for (int e = 0; e < kEffectCount; ++e)
    if (!effects_[e].empty()) counts.effects[e] = effects_[e][i];
  return counts;
}

void Film::AddCounts(int x, int y, const PixelCounts& counts) {
  const size_t i = Index(x, y);
  rays_[i] += counts.rays;
  for (int e = 0; e < kEffectCount; ++e)
    if (!effects_[e].empty()) effects_[e][i] += counts.effects[e];
}

float Film::NestedErrorEstimate(Effect e, int x, int y) const {
  if (!tracks(e)) return 0;
  const std::vector<float>& kept = nested_estimate_[static_cast<int>(e)];
  if (!kept.empty()) return kept[Index(x, y)];
  const double camera = std::max<uint32_t>(1, rays(x, y).camera);
  return static_cast<float>(effect(e, x, y).estimated_error * kErrorUnit / (camera * camera));
}

double Film::MeanNestedErrorEstimate(Effect e) const {
  double sum = 0;
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x) sum += NestedErrorEstimate(e, x, y);
  return size_ ? sum / static_cast<double>(size_) : 0.0;
}

void Film::EstimateFromNestedErrors() {
  TrackErrorEstimate();
  for (Effect e : {Effect::kShadows, Effect::kGlossy}) {
    std::vector<float>& kept = nested_estimate_[static_cast<int>(e)];
    kept.clear();  // from the counts as they are now
    if (!tracks(e)) continue;
    std::vector<float> shares(size_);
    for (int y = 0; y < height_; ++y)
      for (int x = 0; x < width_; ++x) shares[Index(x, y)] = NestedErrorEstimate(e, x, y);
    kept = std::move(shares);
  }
  for (size_t i = 0; i < size_; ++i) {
    float sum = 0;
    for (Effect e : {Effect::kShadows, Effect::kGlossy})
      if (!nested_estimate_[static_cast<int>(e)].empty())
        sum += nested_estimate_[static_cast<int>(e)][i];
    error_estimate_[i] = sum;
  }
}

RayCounts Film::TotalRays() const {
  RayCounts total;
  for (size_t i = 0; i < size_; ++i) total += rays_[i];
  return total;
}

Image Film::ToImage() const {
  Image image(width_, height_);
  image.pixels.assign(colour_.data.get(), colour_.data.get() + size_);
  const auto add_layer = [&](std::string name, auto value_of) {
    ImageLayer layer{std::move(name), std::vector<float>(size_)};
    for (size_t i = 0; i < size_; ++i) layer.values[i] = static_cast<float>(value_of(i));
    image.layers.push_back(std::move(layer));
  };
  add_layer("rays.camera", [&](size_t i) { return rays_[i].camera; });
  add_layer("rays.shadow", [&](size_t i) { return rays_[i].shadow; });
  add_layer("rays.reflection", [&](size_t i) { return rays_[i].reflection; });
  add_layer("rays.refraction", [&](size_t i) { return rays_[i].refraction; });
  add_layer("rays.total", [&](size_t i) { return rays_[i].total(); });
  for (Effect e : kAllEffects) {
    const auto& counts = effects_[static_cast<int>(e)];
    if (counts.empty()) continue;
    add_layer(fmt::format("effect.{}.rays", EffectName(e)),
              [&](size_t i) { return counts[i].rays; });
    add_layer(fmt::format("effect.{}.points", EffectName(e)),
              [&](size_t i) { return counts[i].points; });
    add_layer(fmt::format("effect.{}.refined", EffectName(e)),
              [&](size_t i) { return counts[i].refined; });
  }
  if (tracks_error_estimate())
    add_layer("estimated_relmse", [&](size_t i) { return error_estimate_[i]; });
  return image;
}

}  // namespace adaptrace
