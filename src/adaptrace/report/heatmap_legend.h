#pragma once
// The legend under a readable heatmap (heatmaps.h): a colour bar with ray counts written
// in a tiny bitmap font of our own (digits, '.', 'k' and 'M'; 3 x 5 cells, M 5 wide).

#include <adaptrace/util/image.h>

#include <functional>
#include <string>
#include <string_view>

namespace adaptrace {

// Counts -> [0, 1] on a heatmap's scale: linear or logarithmic between the counts at the
// two ends. With low == high (every pixel the same) everything is at 1.
struct HeatRange {
  bool log = false;
  double low = 0, high = 0;
  float operator()(double count) const;
  double CountAt(float t) const;  // the inverse
  // "log scale, 4 to 68"
  std::string Describe() const;
};

// "4", "5.4", "340", "1200", "12.3k", "1.5M"
std::string FormatCount(double count);

// Pixel size of one font cell for a legend under an image `width` wide: 1 for small maps,
// up to 3.
int LegendCell(int width);
int LegendHeight(int width);
// Width in pixels of `text` at `cell` (1 = 3 x 5 glyphs, one column apart).
int TextWidth(std::string_view text, int cell);
// Draws `text` with its top-left corner at (x, y), in the linear colour `colour`; pixels
// outside the image are skipped. Characters without a glyph are a blank cell.
void DrawText(Image& image, int x, int y, std::string_view text, int cell, const Rgb& colour);

// `map` with a legend strip of LegendHeight(map.width) appended below it: a bar from
// ramp(0) to ramp(1) (display colours) over the map's width, and under it the counts at
// its two ends and at a few round values between, on `range`.
Image WithLegend(const Image& map, const HeatRange& range,
                 const std::function<Rgb(float)>& display_ramp);

}  // namespace adaptrace
