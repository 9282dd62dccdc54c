#include <adaptrace/errors.h>
#include <adaptrace/film.h>
#include <fmt/format.h>
#include <unistd.h>

namespace adaptrace {

size_t FilmBytesPerPixel() {
  constexpr size_t kLayers = 5;  // ray-count layers in the EXR copy
  return sizeof(Rgb) + sizeof(RayCounts) + sizeof(Rgb) + kLayers * sizeof(float);
}

void CheckImageSize(int width, int height, const std::string& what) {
  if (width <= 0 || height <= 0)
    throw InputError(fmt::format("{}: image size must be positive, got {}x{}", what, width, height));
  if (width > kMaxImageSide || height > kMaxImageSide ||
      int64_t{width} * height > kMaxImagePixels)
    throw InputError(fmt::format("{}: image size {}x{} is too large (at most {} per side and {} pixels)",
                                 what, width, height, kMaxImageSide, kMaxImagePixels));
  const double needed = static_cast<double>(width) * height * FilmBytesPerPixel();
  const double available =
      static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
  if (available > 0 && needed > 0.75 * available)
    throw InputError(fmt::format("{}: image size {}x{} needs {:.1f} GiB, more than this machine has ({:.1f} GiB)",
                                 what, width, height, needed / (1 << 30), available / (1 << 30)));
}

Film::Film(int width, int height)
    : width_(width),
      height_(height),
      colour_(static_cast<size_t>(width) * height),
      rays_(static_cast<size_t>(width) * height) {}

RayCounts Film::TotalRays() const {
  RayCounts total;
  for (const RayCounts& r : rays_) total += r;
  return total;
}

Image Film::ToImage() const {
  Image image(width_, height_);
  image.pixels = colour_;
  const auto layer = [&](const char* name, uint64_t RayCounts::*kind) {
    ImageLayer l{name, std::vector<float>(rays_.size())};
    for (size_t i = 0; i < rays_.size(); ++i) l.values[i] = static_cast<float>(rays_[i].*kind);
    image.layers.push_back(std::move(l));
  };
  layer("rays.camera", &RayCounts::camera);
  layer("rays.shadow", &RayCounts::shadow);
  layer("rays.reflection", &RayCounts::reflection);
  layer("rays.refraction", &RayCounts::refraction);
  ImageLayer total{"rays.total", std::vector<float>(rays_.size())};
  for (size_t i = 0; i < rays_.size(); ++i) total.values[i] = static_cast<float>(rays_[i].total());
  image.layers.push_back(std::move(total));
  return image;
}

}  // namespace adaptrace
