#pragma once
// A linear-RGB float image, plus named single-channel float layers (ray counts, variance)
// that travel with it into EXR files.

#include <adaptrace/util/vecmath.h>

#include <string>
#include <vector>

namespace adaptrace {

struct ImageLayer {
  std::string name;           // EXR channel name, e.g. "rays.aa"
  std::vector<float> values;  // width * height, row-major, top row first
};

struct Image {
  int width = 0;
  int height = 0;
  std::vector<Rgb> pixels;  // row-major, top row first
  std::vector<ImageLayer> layers;

  Image() = default;
  Image(int w, int h) : width(w), height(h), pixels(static_cast<size_t>(w) * h) {}
  Rgb& at(int x, int y) { return pixels[static_cast<size_t>(y) * width + x]; }
  const Rgb& at(int x, int y) const { return pixels[static_cast<size_t>(y) * width + x]; }
};

}  // namespace adaptrace
