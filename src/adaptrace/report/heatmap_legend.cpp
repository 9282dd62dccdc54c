#include <adaptrace/report/heatmap_legend.h>
#include <adaptrace/util/image_io.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace adaptrace {

namespace {

// One glyph: up to 5 columns by 5 rows, row strings of '#' (ink) and '.' (blank).
struct Glyph {
  char c;
  std::array<const char*, 5> rows;
};

constexpr Glyph kGlyphs[] = {
    {'0', {"###", "#.#", "#.#", "#.#", "###"}},
    {'1', {".#.", "##.", ".#.", ".#.", "###"}},
    {'2', {"###", "..#", "###", "#..", "###"}},
    {'3', {"###", "..#", "###", "..#", "###"}},
    {'4', {"#.#", "#.#", "###", "..#", "..#"}},
    {'5', {"###", "#..", "###", "..#", "###"}},
    {'6', {"###", "#..", "###", "#.#", "###"}},
    {'7', {"###", "..#", ".#.", ".#.", ".#."}},
    {'8', {"###", "#.#", "###", "#.#", "###"}},
    {'9', {"###", "#.#", "###", "..#", "###"}},
    {'.', {".", ".", ".", ".", "#"}},
    {'k', {"#..", "#.#", "##.", "#.#", "#.#"}},
    {'M', {"#...#", "##.##", "#.#.#", "#...#", "#...#"}},
};

const Glyph* FindGlyph(char c) {
  for (const Glyph& g : kGlyphs)
    if (g.c == c) return &g;
  return nullptr;
}

int GlyphColumns(char c) {
  const Glyph* g = FindGlyph(c);
  return g ? static_cast<int>(std::string_view(g->rows[0]).size()) : 3;
}

Rgb DisplayToLinear(const Rgb& c) {
  return {SrgbToLinear(c.x), SrgbToLinear(c.y), SrgbToLinear(c.z)};
}

void Fill(Image& image, int x0, int y0, int x1, int y1, const Rgb& colour) {
  for (int y = std::max(0, y0); y < std::min(image.height, y1); ++y)
    for (int x = std::max(0, x0); x < std::min(image.width, x1); ++x) image.at(x, y) = colour;
}

// Round values strictly between the ends: 1, 2, 5 x 10^k on a log scale; multiples of a
// round step on a linear one.
std::vector<double> RoundValues(const HeatRange& range) {
  std::vector<double> values;
  if (!(range.high > range.low)) return values;
  if (range.log) {
    for (double decade = std::pow(10.0, std::floor(std::log10(range.low))); decade <= range.high;
         decade *= 10)
      for (double m : {1.0, 2.0, 5.0})
        if (m * decade > range.low && m * decade < range.high) values.push_back(m * decade);
    return values;
  }
  const double raw = (range.high - range.low) / 4;
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  double step = decade;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * decade <= raw) step = m * decade;
  for (double v = std::floor(range.low / step + 1) * step; v < range.high; v += step)
    values.push_back(v);
  return values;
}

}  // namespace

float HeatRange::operator()(double count) const {
  if (!(high > low)) return 1.0f;
  double t =
      log ? (std::log(std::max(count, low)) - std::log(low)) / (std::log(high) - std::log(low))
          : (count - low) / (high - low);
  return static_cast<float>(std::clamp(t, 0.0, 1.0));
}

double HeatRange::CountAt(float t) const {
  if (!(high > low)) return high;
  return log ? low * std::pow(high / low, static_cast<double>(t)) : low + (high - low) * t;
}

std::string HeatRange::Describe() const {
  if (!(high > low)) return fmt::format("{} everywhere", FormatCount(high));
  return fmt::format("{} scale, {} to {}", log ? "log" : "linear", FormatCount(low),
                     FormatCount(high));
}

std::string FormatCount(double count) {
  if (count < 10 && std::abs(count - std::round(count)) > 0.05) return fmt::format("{:.1f}", count);
  if (count < 1e4) return fmt::format("{:.0f}", count);
  if (count < 1e6) return fmt::format("{:.3g}k", count / 1e3);
  if (count < 1e9) return fmt::format("{:.3g}M", count / 1e6);
  return fmt::format("{:.0f}M", count / 1e6);
}

int LegendCell(int width) { return std::clamp(width / 200, 1, 3); }

// Margin 2 cells, bar 4, tick 1, gap 1, text 5, margin 2.
int LegendHeight(int width) { return 15 * LegendCell(width); }

int TextWidth(std::string_view text, int cell) {
  int columns = 0;
  for (char c : text) columns += GlyphColumns(c) + 1;
  return std::max(0, columns - 1) * cell;
}

void DrawText(Image& image, int x, int y, std::string_view text, int cell, const Rgb& colour) {
  for (char c : text) {
    if (const Glyph* g = FindGlyph(c))
      for (int row = 0; row < 5; ++row)
        for (int column = 0; g->rows[row][column]; ++column)
          if (g->rows[row][column] == '#')
            Fill(image, x + column * cell, y + row * cell, x + (column + 1) * cell,
                 y + (row + 1) * cell, colour);
    x += (GlyphColumns(c) + 1) * cell;
  }
}

Image WithLegend(const Image& map, const HeatRange& range,
                 const std::function<Rgb(float)>& display_ramp) {
  const int cell = LegendCell(map.width), strip = LegendHeight(map.width);
  Image out(map.width, map.height + strip);
  std::copy(map.pixels.begin(), map.pixels.end(), out.pixels.begin());
  const int top = map.height;
  Fill(out, 0, top, out.width, out.height, DisplayToLinear(Rgb(0.12f)));
  // The bar spans the strip less its margins (all of it when the map is tiny).
  const int margin = map.width >= 16 * cell ? 2 * cell : 0;
  const int x0 = margin, x1 = map.width - margin, bar_top = top + 2 * cell;
  const int span = std::max(1, x1 - x0 - 1);
  for (int x = x0; x < x1; ++x)
    Fill(out, x, bar_top, x + 1, bar_top + 4 * cell,
         DisplayToLinear(display_ramp(static_cast<float>(x - x0) / span)));
  if (!(range.high > range.low)) {
    // One value everywhere: the bar is one colour; say which count it is.
    const std::string text = FormatCount(range.high);
    DrawText(out, x0 + (x1 - x0 - TextWidth(text, cell)) / 2, bar_top + 6 * cell, text, cell,
             Rgb(1.0f));
    return out;
  }
  // Labels: the two ends first, then the round values between that have room.
  struct Label {
    int left, right;
  };
  std::vector<Label> placed;
  const Rgb ink(1.0f);
  const auto place = [&](double count) {
    const std::string text = FormatCount(count);
    const int tick = x0 + static_cast<int>(std::lround(range(count) * span));
    const int w = TextWidth(text, cell);
    const int left =
        std::clamp(tick - w / 2, std::min(x0, map.width - w), std::max(0, std::max(x0, x1 - w)));
    for (const Label& other : placed)
      // Two and a half glyphs of room between labels, so that "4" and "5" never read "45".
      if (left < other.right + 10 * cell && left + w + 10 * cell > other.left) return;
    placed.push_back({left, left + w});
    Fill(out, std::clamp(tick - cell / 2, 0, map.width - cell), bar_top + 4 * cell,
         std::clamp(tick - cell / 2, 0, map.width - cell) + cell, bar_top + 5 * cell, ink);
    DrawText(out, left, bar_top + 6 * cell, text, cell, ink);
  };
  place(range.low);
  place(range.high);
  for (double v : RoundValues(range)) place(v);
  return out;
}

}  // namespace adaptrace
