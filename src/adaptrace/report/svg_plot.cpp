#include <adaptrace/report/report_format.h>
#include <adaptrace/report/svg_plot.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>

namespace adaptrace {

namespace {

std::string TickLabel(double v, TickStyle style) {
  switch (style) {
    case TickStyle::kSeconds:
      return fmt::format("{:g} s", v);
    case TickStyle::kCount:
      if (v >= 1e9) return fmt::format("{:g}G", v / 1e9);
      if (v >= 1e6) return fmt::format("{:g}M", v / 1e6);
      if (v >= 1e3) return fmt::format("{:g}k", v / 1e3);
      return fmt::format("{:g}", v);
    case TickStyle::kPlain:
      return fmt::format("{:g}", v);
  }
  return "";
}

struct LogAxis {
  double lo = 0, hi = 1;  // log10 of the ends
  double Map(double v, double a, double b) const {
    return a + (std::log10(v) - lo) / (hi - lo) * (b - a);
  }
};

LogAxis MakeLogAxis(double min, double max) {
  LogAxis axis{std::log10(min), std::log10(max)};
  if (axis.hi - axis.lo < 0.3) {
    const double mid = 0.5 * (axis.lo + axis.hi);
    axis.lo = mid - 0.3;
    axis.hi = mid + 0.3;
  }
  const double pad = 0.06 * (axis.hi - axis.lo);
  axis.lo -= pad;
  axis.hi += pad;
  return axis;
}

struct Tick {
  double value;
  bool major;  // labelled
};

std::vector<Tick> LogTicks(const LogAxis& axis) {
  const double span = axis.hi - axis.lo;
  const int first = static_cast<int>(std::floor(axis.lo)),
            last = static_cast<int>(std::ceil(axis.hi));
  const auto inside = [&](double v) {
    const double l = std::log10(v);
    return l >= axis.lo - 1e-9 && l <= axis.hi + 1e-9;
  };
  const auto collect = [&](std::initializer_list<int> labelled, bool minors) {
    std::vector<Tick> ticks;
    for (int k = first; k <= last; ++k)
      for (int m = 1; m <= 9; ++m) {
        const double v = m * std::pow(10.0, k);
        if (!inside(v)) continue;
        const bool major = std::find(labelled.begin(), labelled.end(), m) != labelled.end();
        if (major || minors) ticks.push_back({v, major});
      }
    return ticks;
  };
  const int decade_step = span > 7 ? 2 : 1;
  std::vector<Tick> ticks;
  const auto majors = [](const std::vector<Tick>& t) {
    return std::count_if(t.begin(), t.end(), [](const Tick& tick) { return tick.major; });
  };
  if (span <= 1.8) {
    ticks = collect({1, 2, 5}, true);
  } else {
    ticks = collect({1}, span < 5);
    if (decade_step > 1)
      for (Tick& t : ticks)
        if (t.major && static_cast<int>(std::lround(std::log10(t.value))) % decade_step != 0)
          t.major = false;
  }
  if (majors(ticks) < 2) ticks = collect({1, 2, 5}, true);
  if (majors(ticks) < 2) ticks = collect({1, 2, 3, 4, 5, 6, 7, 8, 9}, false);
  return ticks;
}

}  // namespace

std::string LogPlotSvg(const std::string& id, const std::string& title, const std::string& x_label,
                       TickStyle x_style, const std::string& y_label,
                       const std::vector<PlotSeries>& series, int hidden) {
  constexpr int kWidth = 640, kHeight = 400, kLeft = 80, kRight = 190, kTop = 36, kBottom = 58;
  const double x0 = kLeft, x1 = kWidth - kRight, y0 = kHeight - kBottom, y1 = kTop;
  std::string svg = fmt::format(
      "<svg class=\"plot\" id=\"{0}\" xmlns=\"http://www.w3.org/2000/svg\" width=\"{1}\" "
      "height=\"{2}\" viewBox=\"0 0 {1} {2}\" role=\"img\" aria-labelledby=\"{0}-title\" "
      "font-family=\"system-ui, sans-serif\" font-size=\"12\" fill=\"#222\">\n"
      "<title id=\"{0}-title\">{3}</title>\n"
      "<rect x=\"0\" y=\"0\" width=\"{1}\" height=\"{2}\" fill=\"#fff\"/>\n"
      "<text x=\"{4}\" y=\"22\" text-anchor=\"middle\" font-size=\"14\" "
      "font-weight=\"600\">{3}</text>\n",
      id, kWidth, kHeight, HtmlEscape(title), 0.5 * (x0 + x1));
  double min_x = INFINITY, max_x = -INFINITY, min_y = INFINITY, max_y = -INFINITY;
  for (const PlotSeries& s : series)
    for (const PlotPoint& p : s.points) {
      min_x = std::min(min_x, p.x), max_x = std::max(max_x, p.x);
      min_y = std::min(min_y, p.y), max_y = std::max(max_y, p.y);
    }
  svg += fmt::format(
      "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#444\"/>\n", x0,
      y1, x1 - x0, y0 - y1);
  svg += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\" font-size=\"13\">{}</text>\n",
                     0.5 * (x0 + x1), kHeight - 14, HtmlEscape(x_label));
  svg += fmt::format(
      "<text x=\"18\" y=\"{0}\" text-anchor=\"middle\" font-size=\"13\" "
      "transform=\"rotate(-90 18 {0})\">{1}</text>\n",
      0.5 * (y0 + y1), HtmlEscape(y_label));
  if (!(min_x <= max_x)) {
    svg += fmt::format(
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">no runs with non-zero error to "
        "plot</text>\n</svg>\n",
        0.5 * (x0 + x1), 0.5 * (y0 + y1));
    return svg;
  }
  const LogAxis ax = MakeLogAxis(min_x, max_x), ay = MakeLogAxis(min_y, max_y);
  for (const Tick& t : LogTicks(ax)) {
    const double x = ax.Map(t.value, x0, x1);
    svg += fmt::format(
        "<line x1=\"{0:.1f}\" y1=\"{1}\" x2=\"{0:.1f}\" y2=\"{2}\" stroke=\"{3}\"/>\n"
        "<line x1=\"{0:.1f}\" y1=\"{1}\" x2=\"{0:.1f}\" y2=\"{4}\" stroke=\"#444\"/>\n",
        x, y0, y1, t.major ? "#d8d8d8" : "#efefef", y0 + (t.major ? 6 : 3));
    if (t.major)
      svg += fmt::format("<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n", x,
                         y0 + 20, HtmlEscape(TickLabel(t.value, x_style)));
  }
  for (const Tick& t : LogTicks(ay)) {
    const double y = ay.Map(t.value, y0, y1);
    svg += fmt::format(
        "<line x1=\"{1}\" y1=\"{0:.1f}\" x2=\"{2}\" y2=\"{0:.1f}\" stroke=\"{3}\"/>\n"
        "<line x1=\"{1}\" y1=\"{0:.1f}\" x2=\"{4}\" y2=\"{0:.1f}\" stroke=\"#444\"/>\n",
        y, x0, x1, t.major ? "#d8d8d8" : "#efefef", x0 - (t.major ? 6 : 3));
    if (t.major)
      svg += fmt::format("<text x=\"{}\" y=\"{:.1f}\" text-anchor=\"end\">{}</text>\n", x0 - 9,
                         y + 4, HtmlEscape(TickLabel(t.value, TickStyle::kPlain)));
  }
  int legend_row = 0;
  for (const PlotSeries& s : series) {
    if (s.points.empty()) continue;
    svg += fmt::format("<g class=\"series\" data-family=\"{}\">\n", HtmlEscape(s.name));
    if (s.points.size() > 1) {
      std::string points;
      for (const PlotPoint& p : s.points)
        points += fmt::format("{:.1f},{:.1f} ", ax.Map(p.x, x0, x1), ay.Map(p.y, y0, y1));
      points.pop_back();
      svg += fmt::format(
          "<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"2\"{}/>\n", points,
          s.colour, s.dashed ? " stroke-dasharray=\"6 4\"" : "");
    }
    for (const PlotPoint& p : s.points)
      svg += fmt::format(
          "<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"{}\" fill=\"{}\" stroke=\"#fff\" "
          "stroke-width=\"1\"><title>{}</title></circle>\n",
          ax.Map(p.x, x0, x1), ay.Map(p.y, y0, y1), s.dashed ? "2.5" : "4.5", s.colour,
          HtmlEscape(p.label));
    if (s.points.size() > 1)
      for (const PlotPoint& p : s.points)
        if (!p.tag.empty())
          svg += fmt::format(
              "<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"10\" fill=\"{}\">{}</text>\n",
              ax.Map(p.x, x0, x1) + 6, ay.Map(p.y, y0, y1) - 6, s.colour, HtmlEscape(p.tag));
    const double ly = y1 + 8 + 20 * legend_row++;
    svg += fmt::format(
        "<line x1=\"{0}\" y1=\"{1}\" x2=\"{2}\" y2=\"{1}\" stroke=\"{3}\" stroke-width=\"2\"{8}/>"
        "<circle cx=\"{4}\" cy=\"{1}\" r=\"4.5\" fill=\"{3}\"/>"
        "<text x=\"{5}\" y=\"{6}\">{7}</text>\n</g>\n",
        x1 + 14, ly, x1 + 40, s.colour, x1 + 27, x1 + 48, ly + 4, HtmlEscape(s.name),
        s.dashed ? " stroke-dasharray=\"6 4\"" : "");
  }
  if (hidden > 0)
    svg += fmt::format(
        "<text x=\"{}\" y=\"{}\" text-anchor=\"end\" fill=\"#777\" font-size=\"11\">{} run{} with "
        "zero error "
        "not shown</text>\n",
        x1, kHeight - 2, hidden, hidden == 1 ? "" : "s");
  svg += "</svg>\n";
  return svg;
}

}  // namespace adaptrace
