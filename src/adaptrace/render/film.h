#pragma once
// The film: the colour of every pixel and, next to it, what each pixel cost: rays by kind
// and, for the effects asked for, per-effect counts (the heatmaps' data).

#include <adaptrace/render/ray_counts.h>
#include <adaptrace/util/image.h>

#include <array>
#include <memory>
#include <new>
#include <string>
#include <vector>

namespace adaptrace {

// Largest image side and pixel count we accept, whatever the memory.
constexpr int kMaxImageSide = 32768;
constexpr int64_t kMaxImagePixels = int64_t{1} << 28;

// Refuses (InputError) a size of 0 or an absurd size, before anything is allocated. `what`
// names the source of the size. Whether a render's buffers fit in this machine's memory is
// checked by CheckMemory (memory_budget.h).
void CheckImageSize(int width, int height, const std::string& what);

class Film {
 public:
  // `tracked` says for which effects per-pixel counts are kept.
  Film(int width, int height, std::array<bool, kEffectCount> tracked = {});

  int width() const { return width_; }
  int height() const { return height_; }
  // Inline: it runs once per pixel.
  void Set(int x, int y, const Rgb& colour, const PixelCounts& counts) {
    const size_t i = Index(x, y);
    colour_[i] = colour;
    rays_[i] = counts.rays;
    for (int e = 0; e < kEffectCount; ++e)
      if (!effects_[e].empty()) effects_[e][i] = counts.effects[e];
  }

  // Pixel (x, y) of `from`, a film of the same size and tracked effects: colour and counts.
  void CopyPixel(const Film& from, int x, int y) {
    const size_t i = Index(x, y);
    colour_[i] = from.colour_[i];
    rays_[i] = from.rays_[i];
    for (int e = 0; e < kEffectCount; ++e)
      if (!effects_[e].empty()) effects_[e][i] = from.effects_[e][i];
  }

  // Pixel (x, y)'s counts as Set stored them: rays, and the tracked effects'.
  PixelCounts Counts(int x, int y) const;
  // Adds to pixel (x, y)'s counts rays its colour no longer shows (those of a pass that
  // rendered it before the one that made its colour), so that the film still sums to the
  // render's totals. Call after EstimateFromNestedErrors, which reads the counts.
  void AddCounts(int x, int y, const PixelCounts& counts);

  const Rgb& colour(int x, int y) const { return colour_[Index(x, y)]; }
  const BasicRayCounts<uint32_t>& rays(int x, int y) const { return rays_[Index(x, y)]; }
  bool tracks(Effect e) const { return !effects_[static_cast<int>(e)].empty(); }
  // Per-pixel counts of a tracked effect.
  const BasicEffectCounts<uint32_t>& effect(Effect e, int x, int y) const {
    return effects_[static_cast<int>(e)][Index(x, y)];
  }

  // The `auto` methods' estimate of each pixel's relMSE (the "estimated_relmse" layer): kept
  // once asked for, 0 where nothing estimated it.
  void TrackErrorEstimate() { error_estimate_.assign(size_, 0.0f); }
  bool tracks_error_estimate() const { return !error_estimate_.empty(); }
  void SetErrorEstimate(int x, int y, float relmse) { error_estimate_[Index(x, y)] = relmse; }
  float error_estimate(int x, int y) const { return error_estimate_[Index(x, y)]; }
  // The mean of the estimate over the image: the estimated relMSE of the whole image.
  double MeanErrorEstimate() const;
  // The share of pixel (x, y)'s relMSE that a nested effect's auto points estimated (their
  // sum over the pixel's camera samples, each carrying 1/n of the pixel): 0 when untracked.
  float NestedErrorEstimate(Effect e, int x, int y) const;
  double MeanNestedErrorEstimate(Effect e) const;
  // Tracks the error estimate and sets it from the nested effects' shares (renders whose
  // pixel domain has no estimate of its own); the shares are kept, and NestedErrorEstimate
  // returns them from then on.
  void EstimateFromNestedErrors();

  RayCounts TotalRays() const;
  // Colour plus one layer per ray kind ("rays.camera", ...), per tracked effect
  // ("effect.aa.rays", ...) and the error estimate when tracked ("estimated_relmse").
  Image ToImage() const;

 private:
  size_t Index(int x, int y) const { return static_cast<size_t>(y) * width_ + x; }
  // Left uninitialised (every pixel is Set exactly once by its tile), so the pages are
  // first touched by the rendering threads in parallel rather than zeroed up front.
  template <class T>
  struct Uninitialised {
    struct Free {
      void operator()(T* p) const { ::operator delete[](p); }
    };
    std::unique_ptr<T[], Free> data;
    explicit Uninitialised(size_t n) : data(static_cast<T*>(::operator new[](n * sizeof(T)))) {}
    T& operator[](size_t i) { return data[i]; }
    const T& operator[](size_t i) const { return data[i]; }
  };
  int width_, height_;
  size_t size_;
  Uninitialised<Rgb> colour_;
  Uninitialised<BasicRayCounts<uint32_t>> rays_;
  std::array<std::vector<BasicEffectCounts<uint32_t>>, kEffectCount> effects_;
  std::vector<float> error_estimate_;
  std::array<std::vector<float>, kEffectCount> nested_estimate_;  // EstimateFromNestedErrors
};

}  // namespace adaptrace
