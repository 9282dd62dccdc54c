#pragma once
// A log-log line plot as standalone SVG: series of points with tooltips, labelled ticks at
// 1-2-5 or decades, a legend, and a note of the points left out.

#include <string>
#include <vector>

namespace adaptrace {

struct PlotPoint {
  double x = 0, y = 0;  // both > 0 (log axes)
  std::string label;    // tooltip
  std::string tag;      // written beside the marker on a curve: the eps
};

struct PlotSeries {
  std::string name, colour;
  std::vector<PlotPoint> points;  // drawn as a polyline in this order when more than one
  bool dashed = false;            // a dashed line with small markers (a reference curve)
};

// How the x axis's tick values read: "2 s", "1.5M", "0.01".
enum class TickStyle { kSeconds, kCount, kPlain };

// <svg class="plot" id="ID">: 640 x 400, both axes logarithmic and fitted to the points;
// `hidden` points that could not be drawn (zero error) are counted in a note.
std::string LogPlotSvg(const std::string& id, const std::string& title, const std::string& x_label,
                       TickStyle x_style, const std::string& y_label,
                       const std::vector<PlotSeries>& series, int hidden);

}  // namespace adaptrace
