#pragma once
// The film: the colour of every pixel and, next to it, the rays each pixel cost, by kind.

#include <adaptrace/image.h>
#include <adaptrace/ray_counts.h>

#include <string>
#include <vector>

namespace adaptrace {

// Largest image side and pixel count we accept, whatever the memory.
constexpr int kMaxImageSide = 32768;
constexpr int64_t kMaxImagePixels = int64_t{1} << 28;

// Bytes the film and its output copies take per pixel (colour, counts, image, layers).
size_t FilmBytesPerPixel();

// Refuses (InputError) a size of 0, an absurd size, or one whose buffers would not fit in
// this machine's memory, before anything is allocated. `what` names the source of the size.
void CheckImageSize(int width, int height, const std::string& what);

class Film {
 public:
  Film(int width, int height);

  int width() const { return width_; }
  int height() const { return height_; }
  void Set(int x, int y, const Rgb& colour, const RayCounts& rays) {
    colour_[Index(x, y)] = colour;
    rays_[Index(x, y)] = rays;
  }
  const Rgb& colour(int x, int y) const { return colour_[Index(x, y)]; }
  const RayCounts& rays(int x, int y) const { return rays_[Index(x, y)]; }

  RayCounts TotalRays() const;
  // Colour plus one layer per ray kind ("rays.camera", "rays.shadow", ...).
  Image ToImage() const;

 private:
  size_t Index(int x, int y) const { return static_cast<size_t>(y) * width_ + x; }
  int width_, height_;
  std::vector<Rgb> colour_;
  std::vector<RayCounts> rays_;
};

}  // namespace adaptrace
