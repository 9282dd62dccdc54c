#include <adaptrace/report/assets.h>
#include <adaptrace/report/captions.h>
#include <adaptrace/report/compare_page.h>
#include <adaptrace/report/compare_results.h>
#include <adaptrace/report/report_format.h>
#include <adaptrace/report/svg_plot.h>
#include <adaptrace/report/uniform_curve.h>
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>

namespace adaptrace {

namespace {

using Json = nlohmann::ordered_json;

std::string Lower(std::string_view text) {
  std::string lower(text);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return lower;
}

const char* const kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                                "#ff7f0e", "#17becf", "#8c564b", "#e377c2"};

// One series per family, in plan order; adaptive families' points in eps order.
std::vector<PlotSeries> ErrorSeries(const CompareReport& report, bool by_time, int* hidden) {
  std::vector<PlotSeries> series;
  std::map<std::string, size_t> index;
  std::vector<std::vector<std::pair<float, PlotPoint>>> points;
  *hidden = 0;
  int palette = 0;
  for (size_t i = 0; i < report.results.size(); ++i) {
    const PlannedRun& run = report.plan.runs[i];
    const MethodResult& r = report.results[i];
    auto [it, inserted] = index.emplace(run.family, series.size());
    if (inserted) {
      const Method m = report.plan.layout == CompareLayout::kMethods
                           ? run.run.settings[report.plan.effects[0]].method
                           : Method::kAdaptive;
      std::string colour = m == Method::kBaseline  ? "#888888"
                           : m == Method::kUniform ? "#222222"
                                                   : kPalette[palette++ % 8];
      series.push_back({run.family, colour, {}});
      points.emplace_back();
    }
    const double x = by_time ? r.seconds : static_cast<double>(r.counts.rays.total());
    if (!(r.errors.rel_mse > 0) || !(x > 0)) {
      ++*hidden;
      continue;
    }
    const std::string label =
        fmt::format("({}) {}: {} {}, relMSE {}", run.letter, run.run.label,
                    by_time ? FormatSeconds(x) : GroupedNumber(r.counts.rays.total()),
                    by_time ? "" : "rays", SciNumber(r.errors.rel_mse));
    const std::string tag = run.eps            ? fmt::format("\u03b5 {}", *run.eps)
                            : run.target_error ? fmt::format("target {}", *run.target_error)
                                               : std::string();
    points[it->second].push_back(
        {run.eps.value_or(run.target_error.value_or(0)), {x, r.errors.rel_mse, label, tag}});
  }
  for (size_t s = 0; s < series.size(); ++s) {
    std::stable_sort(points[s].begin(), points[s].end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    for (auto& [eps, p] : points[s]) series[s].points.push_back(std::move(p));
  }
  // The uniform curve the equal-error speedups are read off, dashed.
  const UniformCurve& curve = report.curve;
  if (!curve.points.empty()) {
    PlotSeries line{fmt::format("{} curve", MethodName(curve.effect, curve.method)), "#777777", {}};
    line.dashed = true;
    for (const CurvePoint& p : curve.points) {
      const double x = by_time ? p.seconds : p.rays;
      if (!(p.rel_mse > 0) || !(x > 0)) continue;
      line.points.push_back(
          {x, p.rel_mse,
           fmt::format("{} {} {}: {} {}, relMSE {}", MethodName(curve.effect, curve.method),
                       p.rays_per_point, RaysPhrase(curve.effect),
                       by_time ? FormatSeconds(x) : GroupedNumber(static_cast<uint64_t>(x)),
                       by_time ? "" : "rays", SciNumber(p.rel_mse)),
           ""});
    }
    series.push_back(std::move(line));
  }
  return series;
}

// The figures of the image grids: renders (plus the combined map and the reference) and
// heatmaps, as the compare view lists them too.
struct PageImage {
  std::string name, file, caption, id;
};

std::vector<PageImage> PageImages(const CompareReport& report, bool heatmaps) {
  std::vector<PageImage> images;
  for (size_t i = 0; i < report.results.size(); ++i) {
    const PlannedRun& run = report.plan.runs[i];
    if (heatmaps)
      images.push_back({fmt::format("({}) {} heatmap", run.letter, run.run.label),
                        RunHeatmapFile(run), fmt::format("({}) {}", run.letter, run.caption),
                        "heatmap-" + run.letter});
    else
      images.push_back({fmt::format("({}) {}", run.letter, run.run.label), RunImageFile(run),
                        fmt::format("({}) {} \u2014 {}", run.letter, run.caption,
                                    FormatSeconds(report.results[i].seconds)),
                        "render-" + run.letter});
  }
  if (!heatmaps && report.plan.layout == CompareLayout::kCombination)
    images.push_back(
        {fmt::format("({}) combined heatmap", CombinedLetter(report)), kCombinedHeatmapFile,
         fmt::format("({}) {}", CombinedLetter(report),
                     CombinedMapCaption(report.plan.effects[0], report.plan.effects[1])),
         "render-" + CombinedLetter(report)});
  if (!heatmaps)
    images.push_back({"reference", "reference.png",
                      fmt::format("Reference \u2014 {}, {}{}", report.reference.description,
                                  FormatSeconds(report.reference.seconds),
                                  report.reference.cached ? " (from the cache)" : ""),
                      "render-reference"});
  return images;
}

std::string Td(const std::string& key, const std::string& shown, const std::string& value,
               bool numeric = true) {
  return fmt::format("<td data-key=\"{}\" data-value=\"{}\"{}>{}</td>", key, HtmlEscape(value),
                     numeric ? " class=\"num\"" : "", HtmlEscape(shown));
}

std::string ResultsTable(const CompareReport& report) {
  // Wrapped: a wide table scrolls inside the page rather than widening it.
  std::string html =
      "<div class=\"table-scroll\"><table id=\"results\">\n<thead><tr>"
      "<th data-key=\"letter\">Fig.</th><th data-key=\"label\">Run</th>"
      "<th data-key=\"method\">Method</th><th data-key=\"eps\">\u03b5</th>"
      "<th data-key=\"max_rays\">Max rays</th><th data-key=\"time_s\">Time (s)</th>"
      "<th data-key=\"speedup\">Speedup</th>"
      "<th data-key=\"equal_error_speedup\" title=\"the uniform curve's time at the run's "
      "relMSE / the run's time; ~ extrapolated\">Equal-error speedup</th>"
      "<th data-key=\"equal_error_ray_ratio\" title=\"the uniform curve's rays at the run's "
      "relMSE / the run's rays; ~ extrapolated\">Equal-error rays</th>"
      "<th data-key=\"rays\">Rays</th>"
      "<th data-key=\"rays_per_pixel\">Rays/pixel</th><th data-key=\"mrays_per_s\">Mrays/s</th>"
      "<th data-key=\"refined_fraction\">Refined</th><th data-key=\"relmse\">relMSE</th>"
      "<th data-key=\"rmse\">RMSE</th><th data-key=\"psnr\">PSNR (dB)</th>"
      "<th data-key=\"ssim\">SSIM</th>";
  const bool feature = report.feature.present() && report.feature.pixels > 0;
  if (feature)
    html +=
        "<th data-key=\"feature_relmse\" title=\"relMSE over the feature's pixels\">In-feature "
        "relMSE</th><th data-key=\"feature_amplitude\" title=\"least-squares amplitude of "
        "reference \u2212 featureless in render \u2212 featureless\">Feature kept</th>"
        "<th data-key=\"feature_bias\" title=\"sum (x \u2212 r) / sum r over the "
        "feature\">In-feature bias</th>";
  html += "</tr></thead>\n<tbody>\n";
  for (size_t i = 0; i < report.results.size(); ++i) {
    const PlannedRun& run = report.plan.runs[i];
    const MethodResult& r = report.results[i];
    const Json row = CompareRunJson(report, i);
    const auto speedup = Speedup(report, i);
    const double mrays = r.seconds > 0 ? r.counts.rays.total() / r.seconds / 1e6 : 0;
    const double refined = row["refined_fraction"].get<double>();
    html +=
        fmt::format("<tr class=\"run\" id=\"run-{}\" data-label=\"{}\" title=\"{}\">", run.letter,
                    HtmlEscape(run.run.label), HtmlEscape(SettingsSummary(run.run.settings)));
    html += Td("letter", fmt::format("({})", run.letter), run.letter, false);
    html += Td("label", run.run.label, run.run.label, false);
    html += Td("method", run.method, run.method, false);
    html += run.eps ? Td("eps", fmt::format("{}", *run.eps), fmt::format("{}", *run.eps))
                    : Td("eps", "\u2014", "");
    html += run.max_rays > 0
                ? Td("max_rays", fmt::format("{}", run.max_rays), fmt::format("{}", run.max_rays))
                : Td("max_rays", "\u2014", "");
    // Sub-10 ms runs keep two significant digits instead of reading 0.000.
    const std::string time =
        r.seconds >= 0.01 ? fmt::format("{:.3f}", r.seconds) : fmt::format("{:.2g}", r.seconds);
    html += Td("time_s", time, ExactNumber(r.seconds));
    html += speedup ? Td("speedup", fmt::format("{:.2f}\u00d7", *speedup), ExactNumber(*speedup))
                    : Td("speedup", "\u2014", "");
    for (const bool rays : {false, true}) {
      const char* key = rays ? "equal_error_ray_ratio" : "equal_error_speedup";
      const auto value = rays ? EqualErrorRayRatio(report, i) : EqualErrorSpeedup(report, i);
      std::string shown = EqualErrorText(report, i, rays);  // "~3.21x": x as the speedup's ×
      if (value) shown = shown.substr(0, shown.size() - 1) + "\u00d7";
      html += Td(key, shown.empty() ? "\u2014" : shown, value ? ExactNumber(*value) : "");
    }
    html +=
        Td("rays", GroupedNumber(r.counts.rays.total()), fmt::format("{}", r.counts.rays.total()));
    html += Td("rays_per_pixel", fmt::format("{:.1f}", r.rays_per_pixel),
               ExactNumber(r.rays_per_pixel));
    html += Td("mrays_per_s", fmt::format("{:.2f}", mrays), ExactNumber(mrays));
    html += Td("refined_fraction", fmt::format("{:.1f}%", 100 * refined), ExactNumber(refined));
    html += Td("relmse", SciNumber(r.errors.rel_mse), ExactNumber(r.errors.rel_mse));
    html += Td("rmse", SciNumber(r.errors.rmse), ExactNumber(r.errors.rmse));
    html +=
        Td("psnr", std::isfinite(r.errors.psnr) ? fmt::format("{:.2f}", r.errors.psnr) : "\u221e",
           ExactNumber(r.errors.psnr));
    html += Td("ssim", fmt::format("{:.4f}", r.errors.ssim), ExactNumber(r.errors.ssim));
    if (feature) {
      const FeatureErrors f = MeasureFeature(r.image, report.reference.image, report.feature);
      html += Td("feature_relmse", SciNumber(f.rel_mse), ExactNumber(f.rel_mse));
      html += Td("feature_amplitude", fmt::format("{:.1f}%", 100 * f.amplitude),
                 ExactNumber(f.amplitude));
      html += Td("feature_bias", fmt::format("{:+.2f}%", 100 * f.bias), ExactNumber(f.bias));
    }
    html += "</tr>\n";
  }
  html += "</tbody>\n</table></div>\n";
  return html;
}

// Displayed size of the images in the grids and in the compare view: small renders are
// scaled up (pixelated) so they can be seen at all.
int DisplayScale(int width) { return std::clamp(640 / std::max(width, 1), 1, 32); }

std::string FigureGrid(const std::vector<PageImage>& images, const std::vector<PageImage>& all,
                       int width, int height) {
  std::string html = fmt::format("<div class=\"grid\" style=\"--cell: {}px\">\n",
                                 std::clamp(width * DisplayScale(width) / 2, 160, 400));
  for (const PageImage& im : images) {
    const auto it =
        std::find_if(all.begin(), all.end(), [&](const PageImage& p) { return p.file == im.file; });
    html += fmt::format(
        "<figure id=\"{}\" data-image=\"{}\"><img src=\"{}\" width=\"{}\" height=\"{}\" "
        "alt=\"{}\"><figcaption>{}</figcaption></figure>\n",
        im.id, it - all.begin(), HtmlEscape(im.file), width, height, HtmlEscape(im.name),
        HtmlEscape(im.caption));
  }
  html += "</div>\n";
  return html;
}

}  // namespace

std::string CompareReportHtml(const CompareReport& report) {
  const int width = report.reference.image.width, height = report.reference.image.height;
  const int scale = DisplayScale(width);
  const std::vector<PageImage> renders = PageImages(report, false);
  const std::vector<PageImage> heatmaps = PageImages(report, true);
  std::vector<PageImage> all = renders;
  all.insert(all.end(), heatmaps.begin(), heatmaps.end());
  const std::string title = ReportTitle(report);

  std::string html = fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
      "<link rel=\"icon\" "
      "href=\"data:,\">\n<title>{}</title>\n<style>\n{}</style>\n</head>\n<body>\n",
      HtmlEscape(title), assets::kReportCss);
  html += fmt::format("<h1>{}</h1>\n", HtmlEscape(title));
  html += fmt::format(
      "<p class=\"meta\">Scene <code>{}</code>, {} \u00d7 {} pixels, {}, seed {}; "
      "compared effect{}: {}.</p>\n",
      HtmlEscape(report.scene), width, height,
      report.threads > 0
          ? fmt::format("{} thread{}", report.threads, report.threads == 1 ? "" : "s")
          : std::string("threads: all cores"),
      report.seed, report.plan.effects.size() > 1 ? "s" : "",
      HtmlEscape(EffectsTitle(report.plan)));
  html += fmt::format(
      "<p class=\"meta\">Reference: {} ({}), {}{}. Errors are measured against it; speedup is "
      "{}.</p>\n",
      HtmlEscape(report.reference.description),
      HtmlEscape(SettingsSummary(report.reference.settings)),
      FormatSeconds(report.reference.seconds),
      report.reference.cached ? " to load from the cache" : " to render",
      report.plan.layout == CompareLayout::kMethods
          ? "the uniform run's time divided by the run's time"
          : "not given: a combination has no uniform run");
  if (!report.curve.points.empty())
    html += fmt::format(
        "<p class=\"meta\" id=\"equal-error-note\">Equal-error speedup: the time {} {} "
        "needs for the run's relMSE, read off its curve ({} points, 1 to {} {}, dashed in the "
        "plots; log-log interpolation between its points) divided by the run's time; "
        "equal-error rays likewise in rays. \u201c~\u201d: the run's error is outside the "
        "curve, extrapolated along its end segment; \u201cbeyond the curve\u201d: no "
        "falling segment to extrapolate along. Unlike the speedup, it does not reward a method "
        "for stopping early at a larger error.</p>\n",
        MethodName(report.curve.effect, report.curve.method), EffectTitle(report.curve.effect),
        report.curve.points.size(), report.curve.points.back().rays_per_point,
        RaysPhrase(report.curve.effect));
  if (!report.caption.empty())
    html += fmt::format("<p class=\"caption\">{}</p>\n", HtmlEscape(report.caption));
  if (report.feature.present())
    html += fmt::format(
        "<p class=\"meta\" id=\"feature-note\">Feature: the {} pixels where the reference "
        "differs from the reference of <code>{}</code> (the scene without its feature) by more "
        "than {:g}% of its luminance + 0.1. In-feature relMSE and bias are measured over them; "
        "feature kept is the least-squares amplitude of (reference \u2212 featureless) in "
        "(render \u2212 featureless): 100% keeps all of it, 0% renders the scene as if the "
        "feature were not there.</p>\n",
        report.feature.pixels, HtmlEscape(report.feature.twin), 100 * kFeatureThreshold);

  html += "<h2 id=\"renders\">Renders</h2>\n";
  html += FigureGrid(renders, all, width, height);
  html += "<h2 id=\"heatmaps\">Where the rays went</h2>\n";
  {
    std::string legend;
    if (report.plan.layout == CompareLayout::kMethods)
      legend = fmt::format(
          "Pixels where {} spent rays, in {} over a grey copy of the render: the brighter, the "
          "more rays (full colour = {} rays per point, the configured maximum).",
          EffectTitle(report.plan.effects[0]), Lower(ColourName(report.plan.effects[0])),
          std::max_element(
              report.plan.runs.begin(), report.plan.runs.end(),
              [](const PlannedRun& x, const PlannedRun& y) { return x.max_rays < y.max_rays; })
              ->max_rays);
    else
      legend = CombinedMapCaption(report.plan.effects[0], report.plan.effects[1]);
    html +=
        fmt::format("<p class=\"caption\">{}{}{}</p>\n", HtmlEscape(legend),
                    report.heatmap_caption.empty() ? "" : " ", HtmlEscape(report.heatmap_caption));
  }
  html += FigureGrid(heatmaps, all, width, height);

  html += "<h2 id=\"table\">Results</h2>\n";
  html += ResultsTable(report);
  html +=
      "<p class=\"meta\">relMSE: mean of (x \u2212 r)\u00b2 / (r\u00b2 + 0.01) over pixels and "
      "channels (linear); RMSE: root mean squared error (linear); PSNR: on the 8-bit sRGB "
      "images; SSIM: 8-bit sRGB luminance, 11\u00d711 Gaussian window. Refined: share of the "
      "compared effect's points whose test asked for more rays. Click a column to sort.</p>\n";

  html += "<h2 id=\"plots\">Error against time and rays</h2>\n<div class=\"plots\">\n";
  int hidden = 0;
  std::vector<PlotSeries> by_time = ErrorSeries(report, true, &hidden);
  html += LogPlotSvg("plot-time", "relMSE against wall time", "wall time (s, log scale)",
                     TickStyle::kSeconds, "relMSE (log scale)", by_time, hidden);
  std::vector<PlotSeries> by_rays = ErrorSeries(report, false, &hidden);
  html += LogPlotSvg("plot-rays", "relMSE against rays", "rays shot (log scale)", TickStyle::kCount,
                     "relMSE (log scale)", by_rays, hidden);
  html += "</div>\n";

  // The compare view: the images it offers, as data for the script.
  Json data;
  data["width"] = width;
  data["height"] = height;
  data["scale"] = scale;
  Json list = Json::array();
  for (const PageImage& im : all) list.push_back({{"name", im.name}, {"file", im.file}});
  data["images"] = list;
  // Default: the last run against the reference.
  const size_t reference_index = renders.size() - 1;
  data["default_a"] = report.results.empty() ? 0 : report.results.size() - 1;
  data["default_b"] = reference_index;
  std::string data_text = data.dump();
  std::string safe;
  for (char c : data_text) safe += c == '<' ? std::string("\\u003c") : std::string(1, c);

  const PageImage& first = all[data["default_a"].get<size_t>()];
  const PageImage& second = all[reference_index];
  html += "<section id=\"compare\">\n<h2>Compare two images</h2>\n<div class=\"controls\">\n";
  html +=
      "<label>Left <select id=\"compare-a\"></select></label>\n"
      "<label>Right <select id=\"compare-b\"></select></label>\n"
      "<button id=\"swap\" type=\"button\">Swap</button>\n"
      "<label>Wipe <input type=\"range\" id=\"wipe\" min=\"0\" max=\"100\" value=\"50\"></label>\n"
      "<label>Zoom <input type=\"range\" id=\"zoom\" min=\"1\" max=\"32\" step=\"any\" "
      "value=\"1\"> <output id=\"zoom-value\">1\u00d7</output></label>\n"
      "<button id=\"zoom-reset\" type=\"button\">Reset zoom</button>\n</div>\n";
  html += fmt::format(
      "<div id=\"compare-viewport\" style=\"width: {0}px; height: {1}px\">"
      "<div id=\"compare-stage\" style=\"width: {0}px; height: {1}px\">"
      "<img id=\"compare-img-b\" src=\"{2}\" width=\"{0}\" height=\"{1}\" alt=\"{3}\" "
      "draggable=\"false\">"
      "<img id=\"compare-img-a\" src=\"{4}\" width=\"{0}\" height=\"{1}\" alt=\"{5}\" "
      "draggable=\"false\" style=\"clip-path: inset(0 50% 0 0)\">"
      "<div id=\"compare-divider\" style=\"left: 50%\"></div>"
      "<div id=\"compare-selection\"></div></div></div>\n",
      width * scale, height * scale, HtmlEscape(second.file), HtmlEscape(second.name),
      HtmlEscape(first.file), HtmlEscape(first.name));
  html += "<p id=\"compare-status\"></p>\n</section>\n";

  html +=
      "<h2 id=\"files\">Files</h2>\n<p class=\"files\">"
      "<a href=\"results.json\">results.json</a><a href=\"results.csv\">results.csv</a>"
      "<a href=\"reference.exr\">reference.exr</a><a href=\"reference.png\">reference.png</a>"
      "</p>\n";
  html += fmt::format("<script type=\"application/json\" id=\"compare-data\">{}</script>\n", safe);
  html += fmt::format("<script>\n{}</script>\n</body>\n</html>\n", assets::kReportJs);
  return html;
}

}  // namespace adaptrace
