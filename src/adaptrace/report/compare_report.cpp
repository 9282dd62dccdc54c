#include <adaptrace/render/scene.h>
#include <adaptrace/report/compare_report.h>
#include <adaptrace/report/heatmaps.h>
#include <adaptrace/report/stats.h>
#include <adaptrace/util/errors.h>
#include <adaptrace/util/image_io.h>
#include <adaptrace/util/progress.h>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>

namespace adaptrace {

namespace {

using Json = nlohmann::ordered_json;

// ---- names and captions ------------------------------------------------------------------

bool IsPixelEffect(Effect e) {
  return e == Effect::kAa || e == Effect::kMotion || e == Effect::kDof;
}

std::string Upper(std::string_view text) {
  std::string upper(text);
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return upper;
}

// What N counts, as the paper's captions say it.
std::string RaysPhrase(Effect e) {
  switch (e) {
    case Effect::kAa:
      return "rays per pixel";
    case Effect::kShadows:
      return "shadow rays per point";
    case Effect::kGlossy:
      return "glossy rays per reflective point";
    case Effect::kMotion:
      return "temporal rays per pixel";
    case Effect::kDof:
      return "lens rays per pixel";
  }
  return "rays";
}

std::string Lower(std::string_view text) {
  std::string lower(text);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return lower;
}

std::string EffectTitle(Effect e) {
  switch (e) {
    case Effect::kAa:
      return "antialiasing";
    case Effect::kShadows:
      return "soft shadows";
    case Effect::kGlossy:
      return "glossy reflection";
    case Effect::kMotion:
      return "motion blur";
    case Effect::kDof:
      return "depth of field";
  }
  return "?";
}

// The caption of a run of one effect's method, as figures 3, 5, 7 and 8 of the paper.
std::string MethodCaption(Effect e, Method m, int rays) {
  switch (m) {
    case Method::kBaseline:
      switch (e) {
        case Effect::kAa:
          return "No antialiasing";
        case Effect::kShadows:
          return "Perfect shadows\u2014no soft shadows";
        case Effect::kGlossy:
          return "Perfect reflections\u2014no glossiness";
        case Effect::kMotion:
          return "No motion blur";
        case Effect::kDof:
          return "No depth of field";
      }
      break;
    case Method::kUniform:
      return fmt::format("{} {}", rays, RaysPhrase(e));
    case Method::kStratified:
      return fmt::format("{} stratified {}", rays, RaysPhrase(e));
    case Method::kJittered:
      return fmt::format("{} jittered {}", rays, RaysPhrase(e));
    case Method::kAdaptive:
      return "Adaptive";
    default:
      return Upper(MethodName(e, m));
  }
  return "?";
}

// "antialiasing TUM", "adaptive glossiness", "soft shadowing FPM": the phrases of the
// captions of figures 11 and 12.
std::string EffectMethodPhrase(Effect e, Method m) {
  std::string noun;
  switch (e) {
    case Effect::kAa:
      noun = "antialiasing";
      break;
    case Effect::kShadows:
      noun = "soft shadowing";
      break;
    case Effect::kGlossy:
      noun = "glossiness";
      break;
    case Effect::kMotion:
      noun = "motion blur";
      break;
    case Effect::kDof:
      noun = "depth of field";
      break;
  }
  if (m == Method::kAdaptive || m == Method::kUniform || m == Method::kStratified ||
      m == Method::kJittered)
    return fmt::format("{} {}", MethodName(e, m), noun);
  return fmt::format("{} {}", noun, Upper(MethodName(e, m)));
}

std::string ColourName(Effect e) {
  switch (e) {
    case Effect::kAa:
      return "Red";
    case Effect::kShadows:
      return "Green";
    case Effect::kGlossy:
      return "Yellow";
    case Effect::kMotion:
      return "Cyan";
    case Effect::kDof:
      return "Orange";
  }
  return "?";
}

std::string SolelyPhrase(Effect e) {
  switch (e) {
    case Effect::kAa:
      return "solely antialiased";
    case Effect::kShadows:
      return "solely soft-shadowed";
    case Effect::kGlossy:
      return "solely glossied";
    case Effect::kMotion:
      return "solely motion-blurred";
    case Effect::kDof:
      return "solely defocused";
  }
  return "?";
}

std::string CombinedMapCaption(Effect a, Effect b) {
  const bool blue =
      (a == Effect::kAa && b == Effect::kGlossy) || (a == Effect::kGlossy && b == Effect::kAa);
  return fmt::format("Visualization of the adaptive methods. {}: {}, {}: {}, {}: both.",
                     ColourName(a), SolelyPhrase(a), ColourName(b), SolelyPhrase(b),
                     blue ? "Blue" : "Magenta");
}

// Every effect that is on: "aa tum 256 eps 0.05, shadows uniform 4".
std::string SettingsSummary(const RenderSettings& settings) {
  std::vector<std::string> parts;
  for (Effect e : kAllEffects) {
    const EffectSettings& s = settings[e];
    if (s.method == Method::kBaseline) continue;
    std::string part = fmt::format("{} {} {}", EffectName(e), MethodName(e, s.method), s.rays);
    if (IsAdaptive(s.method)) part += fmt::format(" eps {}", s.eps);
    if (s.method == Method::kSqm)
      part += fmt::format(" depth {}{}", s.sqm_depth, s.sqm_reuse ? " reuse" : "");
    parts.push_back(part);
  }
  if (parts.empty()) return "all effects off";
  return fmt::format("{}", fmt::join(parts, ", "));
}

std::string FileStem(const std::string& letter, const std::string& label) {
  std::string stem = letter;
  bool dash = true;
  for (char c : label) {
    const bool keep = std::isalnum(static_cast<unsigned char>(c)) || c == '.';
    if (keep) {
      if (dash) stem += '-';
      stem += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      dash = false;
    } else {
      dash = true;
    }
  }
  return stem;
}

std::string Letter(size_t index) {
  std::string letter;
  do {
    letter.insert(letter.begin(), static_cast<char>('a' + index % 26));
    index /= 26;
  } while (index-- > 0);
  return letter;
}

std::string JoinNames(const std::vector<std::string_view>& names) {
  return fmt::format("{}", fmt::join(names, ", "));
}

void CheckRays(int rays) {
  if (rays < 1 || rays > kMaxRaysPerPoint)
    throw InputError(
        fmt::format("--max: the ray count must be 1 to {}, got {}", kMaxRaysPerPoint, rays));
}

// ---- planning ----------------------------------------------------------------------------

ComparePlan PlanMethods(const RenderSettings& scene_settings, const CompareRequest& request) {
  const Effect effect = request.effects.front();
  const EffectSettings& scene_effect = scene_settings[effect];
  const int max_rays = request.max_rays.value_or(scene_effect.rays);
  CheckRays(max_rays);

  std::vector<float> eps_list = request.eps;
  if (eps_list.empty()) eps_list.push_back(scene_effect.eps);
  for (size_t i = 0; i < eps_list.size(); ++i) {
    if (!std::isfinite(eps_list[i]) || eps_list[i] < 0)
      throw InputError(fmt::format("--eps: eps must be a number >= 0, got {}", eps_list[i]));
    for (size_t j = 0; j < i; ++j)
      if (eps_list[j] == eps_list[i])
        throw InputError(fmt::format("--eps: {} is listed twice", eps_list[i]));
  }
  std::sort(eps_list.begin(), eps_list.end());

  // Methods in the order MethodNames lists them: off, uniform first, then adaptive ones.
  const std::vector<std::string_view> names = MethodNames(effect);
  std::vector<std::string_view> chosen;
  if (request.methods.empty()) {
    for (std::string_view name : names) {
      const Method m = *ParseMethod(effect, name);
      if (m != Method::kStratified && m != Method::kJittered) chosen.push_back(name);
    }
  } else {
    std::set<std::string> seen;
    for (const std::string& name : request.methods) {
      if (!ParseMethod(effect, name))
        throw InputError(fmt::format("--methods: {} has no method \"{}\"; its methods are: {}",
                                     EffectName(effect), name, JoinNames(names)));
      if (!seen.insert(name).second)
        throw InputError(fmt::format("--methods: \"{}\" is listed twice", name));
    }
    for (std::string_view name : names)
      if (seen.count(std::string(name))) chosen.push_back(name);
  }
  const bool any_adaptive = std::any_of(chosen.begin(), chosen.end(), [&](std::string_view n) {
    return IsAdaptive(*ParseMethod(effect, n));
  });
  if (!request.eps.empty() && !any_adaptive)
    throw InputError(fmt::format("--eps: none of the methods ({}) is adaptive", JoinNames(chosen)));

  ComparePlan plan;
  plan.layout = CompareLayout::kMethods;
  plan.effects = {effect};
  plan.reference_effect = effect;
  plan.reference_base = scene_settings;
  const auto add = [&](Method method, std::string label, std::optional<float> eps) {
    RenderSettings settings = scene_settings;
    settings[effect].method = method;
    settings[effect].rays = max_rays;
    if (eps) settings[effect].eps = *eps;
    ValidateRenderSettings(settings, fmt::format("compare run \"{}\"", label));
    PlannedRun run;
    run.letter = Letter(plan.runs.size());
    run.method = std::string(MethodName(effect, method));
    run.eps = eps;
    run.max_rays = method == Method::kBaseline ? 0 : max_rays;
    run.family = run.method;
    run.caption = MethodCaption(effect, method, max_rays);
    if (eps && eps_list.size() > 1) run.caption += fmt::format(", \u03b5 = {}", *eps);
    run.file_stem = FileStem(run.letter, label);
    run.run = {std::move(label), settings};
    plan.runs.push_back(std::move(run));
  };
  for (std::string_view name : chosen) {
    const Method method = *ParseMethod(effect, name);
    if (method == Method::kBaseline)
      add(method, std::string(name), std::nullopt);
    else if (!IsAdaptive(method))
      add(method, fmt::format("{} {}", name, max_rays), std::nullopt);
    else
      for (float eps : eps_list) add(method, fmt::format("{} eps {}", name, eps), eps);
  }
  return plan;
}

ComparePlan PlanCombination(const RenderSettings& scene_settings, const CompareRequest& request) {
  const Effect a = request.effects[0], b = request.effects[1];
  if (a == b)
    throw InputError(fmt::format("--effect: a combination needs two different effects, got {0}+{0}",
                                 EffectName(a)));
  if (!IsPixelEffect(a) && !IsPixelEffect(b))
    throw InputError(fmt::format(
        "--effect {}+{}: a combination needs a pixel effect (aa, motion or dof) to make its "
        "reference converge",
        EffectName(a), EffectName(b)));
  if (!request.eps.empty())
    throw InputError("--eps: a combination uses each effect's eps from the scene");

  RenderSettings both = scene_settings;
  if (!request.methods.empty()) {
    if (request.methods.size() != 2)
      throw InputError(
          fmt::format("--methods: a combination takes one method per effect ({} then {}), got {}",
                      EffectName(a), EffectName(b), request.methods.size()));
    for (int i = 0; i < 2; ++i) {
      const Effect e = request.effects[i];
      const auto method = ParseMethod(e, request.methods[i]);
      if (!method)
        throw InputError(fmt::format("--methods: {} has no method \"{}\"; its methods are: {}",
                                     EffectName(e), request.methods[i], JoinNames(MethodNames(e))));
      both[e].method = *method;
    }
  }
  for (Effect e : {a, b}) {
    if (both[e].method == Method::kBaseline)
      throw InputError(fmt::format(
          "--effect: {} is off ({}) in this scene; give the methods to combine with --methods",
          EffectName(e), MethodName(e, Method::kBaseline)));
    if (request.max_rays) {
      CheckRays(*request.max_rays);
      both[e].rays = *request.max_rays;
    }
  }

  ComparePlan plan;
  plan.layout = CompareLayout::kCombination;
  plan.effects = {a, b};
  plan.reference_effect = IsPixelEffect(a) ? a : b;
  const Effect inner = plan.reference_effect == a ? b : a;
  plan.reference_base = both;
  plan.reference_base[inner].method = Method::kUniform;
  plan.reference_base[inner].rays = kCombinationReferenceInnerRays;

  const auto phrase = [&](Effect e) {
    return fmt::format("{} {}", EffectName(e), MethodName(e, both[e].method));
  };
  const auto add = [&](RenderSettings settings, std::string label, std::string method,
                       std::string caption) {
    ValidateRenderSettings(settings, fmt::format("compare run \"{}\"", label));
    PlannedRun run;
    run.letter = Letter(plan.runs.size());
    run.method = std::move(method);
    run.max_rays = settings[a].method == Method::kBaseline ? settings[b].rays : settings[a].rays;
    run.family = label;
    run.caption = std::move(caption);
    run.file_stem = FileStem(run.letter, label);
    run.run = {std::move(label), std::move(settings)};
    plan.runs.push_back(std::move(run));
  };
  for (Effect only : {a, b}) {
    RenderSettings settings = both;
    settings[only == a ? b : a].method = Method::kBaseline;
    add(settings, "only " + phrase(only), phrase(only),
        "Only " + EffectMethodPhrase(only, both[only].method));
  }
  add(both, phrase(a) + " + " + phrase(b), phrase(a) + " + " + phrase(b),
      fmt::format("Both {} and {}", EffectMethodPhrase(a, both[a].method),
                  EffectMethodPhrase(b, both[b].method)));
  return plan;
}

std::string ReferenceDescription(const ComparePlan& plan, int rays) {
  const Effect e = plan.reference_effect;
  std::string text =
      fmt::format("{} {} {}", e == Effect::kAa ? "stratified" : "uniform", rays, RaysPhrase(e));
  if (plan.layout == CompareLayout::kCombination) {
    const Effect inner = plan.effects[0] == e ? plan.effects[1] : plan.effects[0];
    text +=
        fmt::format(", each with {} uniform {}", kCombinationReferenceInnerRays, RaysPhrase(inner));
  }
  return text;
}

// ---- formatting --------------------------------------------------------------------------

std::string Escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

Json Number(double value) {
  if (!std::isfinite(value)) return nullptr;
  return value;
}

// Exact value for data-value attributes and CSV ("inf" for an infinite PSNR).
std::string Exact(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return fmt::format("{}", value);
}

std::string Sci(double value) {
  if (!std::isfinite(value)) return Exact(value);
  if (value == 0) return "0";
  return fmt::format("{:.3e}", value);
}

std::string Grouped(uint64_t value) {
  std::string digits = fmt::format("{}", value), out;
  for (size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += "\u2009";  // thin space
    out += digits[i];
  }
  return out;
}

// ---- SVG plots ---------------------------------------------------------------------------

struct PlotPoint {
  double x = 0, y = 0;
  std::string label;  // tooltip
  std::string tag;    // written beside the marker on a curve: the eps
};

struct PlotSeries {
  std::string name, colour;
  std::vector<PlotPoint> points;
};

enum class TickStyle { kSeconds, kCount, kPlain };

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
      id, kWidth, kHeight, Escape(title), 0.5 * (x0 + x1));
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
                     0.5 * (x0 + x1), kHeight - 14, Escape(x_label));
  svg += fmt::format(
      "<text x=\"18\" y=\"{0}\" text-anchor=\"middle\" font-size=\"13\" "
      "transform=\"rotate(-90 18 {0})\">{1}</text>\n",
      0.5 * (y0 + y1), Escape(y_label));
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
                         y0 + 20, Escape(TickLabel(t.value, x_style)));
  }
  for (const Tick& t : LogTicks(ay)) {
    const double y = ay.Map(t.value, y0, y1);
    svg += fmt::format(
        "<line x1=\"{1}\" y1=\"{0:.1f}\" x2=\"{2}\" y2=\"{0:.1f}\" stroke=\"{3}\"/>\n"
        "<line x1=\"{1}\" y1=\"{0:.1f}\" x2=\"{4}\" y2=\"{0:.1f}\" stroke=\"#444\"/>\n",
        y, x0, x1, t.major ? "#d8d8d8" : "#efefef", x0 - (t.major ? 6 : 3));
    if (t.major)
      svg += fmt::format("<text x=\"{}\" y=\"{:.1f}\" text-anchor=\"end\">{}</text>\n", x0 - 9,
                         y + 4, Escape(TickLabel(t.value, TickStyle::kPlain)));
  }
  int legend_row = 0;
  for (const PlotSeries& s : series) {
    if (s.points.empty()) continue;
    svg += fmt::format("<g class=\"series\" data-family=\"{}\">\n", Escape(s.name));
    if (s.points.size() > 1) {
      std::string points;
      for (const PlotPoint& p : s.points)
        points += fmt::format("{:.1f},{:.1f} ", ax.Map(p.x, x0, x1), ay.Map(p.y, y0, y1));
      points.pop_back();
      svg +=
          fmt::format("<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"2\"/>\n",
                      points, s.colour);
    }
    for (const PlotPoint& p : s.points)
      svg += fmt::format(
          "<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"4.5\" fill=\"{}\" stroke=\"#fff\" "
          "stroke-width=\"1\"><title>{}</title></circle>\n",
          ax.Map(p.x, x0, x1), ay.Map(p.y, y0, y1), s.colour, Escape(p.label));
    if (s.points.size() > 1)
      for (const PlotPoint& p : s.points)
        if (!p.tag.empty())
          svg += fmt::format(
              "<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"10\" fill=\"{}\">{}</text>\n",
              ax.Map(p.x, x0, x1) + 6, ay.Map(p.y, y0, y1) - 6, s.colour, Escape(p.tag));
    const double ly = y1 + 8 + 20 * legend_row++;
    svg += fmt::format(
        "<line x1=\"{0}\" y1=\"{1}\" x2=\"{2}\" y2=\"{1}\" stroke=\"{3}\" stroke-width=\"2\"/>"
        "<circle cx=\"{4}\" cy=\"{1}\" r=\"4.5\" fill=\"{3}\"/>"
        "<text x=\"{5}\" y=\"{6}\">{7}</text>\n</g>\n",
        x1 + 14, ly, x1 + 40, s.colour, x1 + 27, x1 + 48, ly + 4, Escape(s.name));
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
                    by_time ? FormatSeconds(x) : Grouped(r.counts.rays.total()),
                    by_time ? "" : "rays", Sci(r.errors.rel_mse));
    points[it->second].push_back({run.eps.value_or(0),
                                  {x, r.errors.rel_mse, label,
                                   run.eps ? fmt::format("\u03b5 {}", *run.eps) : std::string()}});
  }
  for (size_t s = 0; s < series.size(); ++s) {
    std::stable_sort(points[s].begin(), points[s].end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    for (auto& [eps, p] : points[s]) series[s].points.push_back(std::move(p));
  }
  return series;
}

// ---- report contents ---------------------------------------------------------------------

std::string ImageFile(const PlannedRun& run) { return run.file_stem + ".png"; }
std::string HeatmapFile(const PlannedRun& run) { return run.file_stem + "-heatmap.png"; }
constexpr const char* kCombinedFile = "d-combined-heatmap.png";

// The combination's (d): the letter after the runs.
std::string CombinedLetter(const CompareReport& report) { return Letter(report.plan.runs.size()); }

std::string EffectsName(const ComparePlan& plan) {
  std::vector<std::string_view> names;
  for (Effect e : plan.effects) names.push_back(EffectName(e));
  return fmt::format("{}", fmt::join(names, "+"));
}

std::string EffectsTitle(const ComparePlan& plan) {
  std::vector<std::string> names;
  for (Effect e : plan.effects) names.push_back(EffectTitle(e));
  return fmt::format("{}", fmt::join(names, " + "));
}

Json RunJson(const CompareReport& report, size_t i) {
  const PlannedRun& run = report.plan.runs[i];
  const MethodResult& r = report.results[i];
  const auto& effect = r.counts.effect(report.plan.effects[0]);
  const auto speedup = Speedup(report, i);
  Json row;
  row["letter"] = run.letter;
  row["label"] = run.run.label;
  row["caption"] = run.caption;
  row["method"] = run.method;
  // eps as written (0.05, not the float's 0.05000000074505806).
  row["eps"] = run.eps ? Json(std::stod(fmt::format("{}", *run.eps))) : Json(nullptr);
  row["max_rays"] = run.max_rays > 0 ? Json(run.max_rays) : Json(nullptr);
  row["settings"] = SettingsSummary(run.run.settings);
  row["time_s"] = r.seconds;
  // Time inside the compared effect's estimator, per thread (as the stats' effects.<e>.time_s).
  row["effect_time_s"] = r.effect_seconds.TotalPerThread(report.plan.effects[0], r.threads);
  row["rays"] = r.counts.rays.total();
  row["camera_rays"] = r.counts.rays.camera;
  row["shadow_rays"] = r.counts.rays.shadow;
  row["reflection_rays"] = r.counts.rays.reflection;
  row["refraction_rays"] = r.counts.rays.refraction;
  row["rays_per_pixel"] = r.rays_per_pixel;
  row["mrays_per_s"] = Number(r.seconds > 0 ? r.counts.rays.total() / r.seconds / 1e6 : NAN);
  row["points"] = effect.points;
  row["refined"] = effect.refined;
  row["refined_fraction"] =
      effect.points ? static_cast<double>(effect.refined) / effect.points : 0.0;
  row["relmse"] = Number(r.errors.rel_mse);
  row["rmse"] = Number(r.errors.rmse);
  row["psnr"] = Number(r.errors.psnr);
  row["ssim"] = Number(r.errors.ssim);
  row["speedup"] = speedup ? Number(*speedup) : Json(nullptr);
  row["image"] = ImageFile(run);
  row["heatmap"] = HeatmapFile(run);
  return row;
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
      images.push_back({fmt::format("({}) {} heatmap", run.letter, run.run.label), HeatmapFile(run),
                        fmt::format("({}) {}", run.letter, run.caption), "heatmap-" + run.letter});
    else
      images.push_back({fmt::format("({}) {}", run.letter, run.run.label), ImageFile(run),
                        fmt::format("({}) {} \u2014 {}", run.letter, run.caption,
                                    FormatSeconds(report.results[i].seconds)),
                        "render-" + run.letter});
  }
  if (!heatmaps && report.plan.layout == CompareLayout::kCombination)
    images.push_back(
        {fmt::format("({}) combined heatmap", CombinedLetter(report)), kCombinedFile,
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

std::string PageTitle(const CompareReport& report) {
  return report.title.empty()
             ? fmt::format("compare {}: {}", report.scene, EffectsTitle(report.plan))
             : report.title;
}

std::string Td(const std::string& key, const std::string& shown, const std::string& value,
               bool numeric = true) {
  return fmt::format("<td data-key=\"{}\" data-value=\"{}\"{}>{}</td>", key, Escape(value),
                     numeric ? " class=\"num\"" : "", Escape(shown));
}

std::string ResultsTable(const CompareReport& report) {
  std::string html =
      "<table id=\"results\">\n<thead><tr>"
      "<th data-key=\"letter\">Fig.</th><th data-key=\"label\">Run</th>"
      "<th data-key=\"method\">Method</th><th data-key=\"eps\">\u03b5</th>"
      "<th data-key=\"max_rays\">Max rays</th><th data-key=\"time_s\">Time (s)</th>"
      "<th data-key=\"speedup\">Speedup</th><th data-key=\"rays\">Rays</th>"
      "<th data-key=\"rays_per_pixel\">Rays/pixel</th><th data-key=\"mrays_per_s\">Mrays/s</th>"
      "<th data-key=\"refined_fraction\">Refined</th><th data-key=\"relmse\">relMSE</th>"
      "<th data-key=\"rmse\">RMSE</th><th data-key=\"psnr\">PSNR (dB)</th>"
      "<th data-key=\"ssim\">SSIM</th></tr></thead>\n<tbody>\n";
  for (size_t i = 0; i < report.results.size(); ++i) {
    const PlannedRun& run = report.plan.runs[i];
    const MethodResult& r = report.results[i];
    const Json row = RunJson(report, i);
    const auto speedup = Speedup(report, i);
    const double mrays = r.seconds > 0 ? r.counts.rays.total() / r.seconds / 1e6 : 0;
    const double refined = row["refined_fraction"].get<double>();
    html +=
        fmt::format("<tr class=\"run\" id=\"run-{}\" data-label=\"{}\" title=\"{}\">", run.letter,
                    Escape(run.run.label), Escape(SettingsSummary(run.run.settings)));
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
    html += Td("time_s", time, Exact(r.seconds));
    html += speedup ? Td("speedup", fmt::format("{:.2f}\u00d7", *speedup), Exact(*speedup))
                    : Td("speedup", "\u2014", "");
    html += Td("rays", Grouped(r.counts.rays.total()), fmt::format("{}", r.counts.rays.total()));
    html += Td("rays_per_pixel", fmt::format("{:.1f}", r.rays_per_pixel), Exact(r.rays_per_pixel));
    html += Td("mrays_per_s", fmt::format("{:.2f}", mrays), Exact(mrays));
    html += Td("refined_fraction", fmt::format("{:.1f}%", 100 * refined), Exact(refined));
    html += Td("relmse", Sci(r.errors.rel_mse), Exact(r.errors.rel_mse));
    html += Td("rmse", Sci(r.errors.rmse), Exact(r.errors.rmse));
    html +=
        Td("psnr", std::isfinite(r.errors.psnr) ? fmt::format("{:.2f}", r.errors.psnr) : "\u221e",
           Exact(r.errors.psnr));
    html += Td("ssim", fmt::format("{:.4f}", r.errors.ssim), Exact(r.errors.ssim));
    html += "</tr>\n";
  }
  html += "</tbody>\n</table>\n";
  return html;
}

// Displayed size of the images in the grids and in the compare view: small renders are
// scaled up (pixelated) so they can be seen at all.
int DisplayScale(int width) { return std::clamp(640 / std::max(width, 1), 1, 32); }

constexpr const char* kPageCss = R"CSS(
:root { color-scheme: light; }
body { font: 15px/1.45 system-ui, -apple-system, "Segoe UI", Roboto, sans-serif; margin: 0 auto;
       max-width: 1400px; padding: 16px 24px 48px; color: #1b1b1b; background: #fafafa; }
h1 { font-size: 1.5em; margin: 0.2em 0; }
h2 { font-size: 1.2em; margin: 1.6em 0 0.5em; border-bottom: 1px solid #ddd; }
p.meta { color: #555; margin: 0.2em 0; }
p.caption { max-width: 70em; }
.grid { display: grid; gap: 14px; grid-template-columns: repeat(auto-fill, minmax(var(--cell), 1fr)); }
figure { margin: 0; background: #fff; border: 1px solid #ddd; padding: 6px; cursor: pointer; }
figure img { display: block; width: 100%; height: auto; image-rendering: pixelated; }
figcaption { font-size: 0.9em; padding-top: 4px; text-align: center; }
figure.selected { outline: 3px solid #1f77b4; }
table { border-collapse: collapse; background: #fff; font-size: 0.9em; }
th, td { border: 1px solid #ddd; padding: 3px 7px; }
th { background: #f0f0f0; cursor: pointer; user-select: none; white-space: nowrap; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
tr.run:hover { background: #f3f8ff; }
.plots { display: flex; flex-wrap: wrap; gap: 16px; }
svg.plot { background: #fff; border: 1px solid #ddd; max-width: 100%; height: auto; }
#compare .controls { display: flex; flex-wrap: wrap; gap: 14px; align-items: center; margin-bottom: 8px; }
#compare-viewport { overflow: auto; border: 1px solid #bbb; background: #222; max-width: 100%;
                    position: relative; }
#compare-stage { position: relative; cursor: crosshair; }
#compare-stage img { position: absolute; left: 0; top: 0; width: 100%; height: 100%;
                     image-rendering: pixelated; user-select: none; -webkit-user-drag: none; }
#compare-divider { position: absolute; top: 0; bottom: 0; width: 2px; margin-left: -1px;
                   background: #ffeb3b; pointer-events: none; }
#compare-selection { position: absolute; border: 1px dashed #ffeb3b; background: rgba(255,235,59,0.15);
                     pointer-events: none; display: none; }
#compare-status { color: #555; font-size: 0.9em; }
.files a { margin-right: 1em; }
)CSS";

constexpr const char* kPageScript = R"JS(
(function () {
  'use strict';
  var dataNode = document.getElementById('compare-data');
  if (!dataNode) return;
  var data = JSON.parse(dataNode.textContent);
  var $ = function (id) { return document.getElementById(id); };
  var selA = $('compare-a'), selB = $('compare-b'), imgA = $('compare-img-a'), imgB = $('compare-img-b');
  var wipe = $('wipe'), zoom = $('zoom'), zoomValue = $('zoom-value'), viewport = $('compare-viewport');
  var stage = $('compare-stage'), divider = $('compare-divider'), box = $('compare-selection');
  var status = $('compare-status');
  var W = data.width * data.scale, H = data.height * data.scale;
  var mode = 'wipe';
  var level = 1;

  data.images.forEach(function (im, i) {
    selA.appendChild(new Option(im.name, String(i)));
    selB.appendChild(new Option(im.name, String(i)));
  });
  selA.value = String(data.default_a);
  selB.value = String(data.default_b);

  function current(sel) { return data.images[Number(sel.value)] || data.images[0]; }

  function update() {
    var a = current(selA), b = current(selB);
    if (imgA.getAttribute('src') !== a.file) imgA.setAttribute('src', a.file);
    if (imgB.getAttribute('src') !== b.file) imgB.setAttribute('src', b.file);
    imgA.alt = a.name;
    imgB.alt = b.name;
    var p = mode === 'a' ? 100 : mode === 'b' ? 0 : Number(wipe.value);
    imgA.style.clipPath = 'inset(0 ' + (100 - p) + '% 0 0)';
    divider.style.left = p + '%';
    divider.style.display = mode === 'wipe' ? 'block' : 'none';
    var shown = mode === 'a' ? 'showing ' + a.name : mode === 'b' ? 'showing ' + b.name :
        a.name + ' left of the line, ' + b.name + ' right of it';
    status.textContent = shown + ' \u2014 zoom ' + level.toFixed(2).replace(/\.?0+$/, '') +
        '\u00d7. Click the image to toggle between the two, drag a rectangle to zoom on it.';
    document.querySelectorAll('figure[data-image]').forEach(function (f) {
      var i = f.getAttribute('data-image');
      f.classList.toggle('selected', i === selA.value || i === selB.value);
    });
  }

  function setZoom(z, cx, cy) {
    z = Math.max(1, Math.min(32, z));
    // Keep the image point under (cx, cy) of the viewport in place.
    if (cx === undefined) { cx = viewport.clientWidth / 2; cy = viewport.clientHeight / 2; }
    var ix = (viewport.scrollLeft + cx) / level, iy = (viewport.scrollTop + cy) / level;
    level = z;
    stage.style.width = (W * z) + 'px';
    stage.style.height = (H * z) + 'px';
    zoom.value = String(z);
    zoomValue.textContent = z.toFixed(2).replace(/\.?0+$/, '') + '\u00d7';
    viewport.scrollLeft = ix * z - cx;
    viewport.scrollTop = iy * z - cy;
    update();
  }

  viewport.style.width = W + 'px';
  viewport.style.height = H + 'px';
  setZoom(1);

  selA.addEventListener('change', update);
  selB.addEventListener('change', update);
  wipe.addEventListener('input', function () { mode = 'wipe'; update(); });
  zoom.addEventListener('input', function () { setZoom(Number(zoom.value)); });
  $('zoom-reset').addEventListener('click', function () { setZoom(1); viewport.scrollLeft = 0; viewport.scrollTop = 0; });
  $('swap').addEventListener('click', function () {
    var t = selA.value; selA.value = selB.value; selB.value = t; update();
  });

  var drag = null;
  function local(e) {
    var r = stage.getBoundingClientRect();
    return { x: Math.max(0, Math.min(r.width, e.clientX - r.left)), y: Math.max(0, Math.min(r.height, e.clientY - r.top)) };
  }
  stage.addEventListener('mousedown', function (e) {
    if (e.button !== 0) return;
    e.preventDefault();
    drag = local(e);
  });
  window.addEventListener('mousemove', function (e) {
    if (!drag) return;
    var p = local(e);
    box.style.display = 'block';
    box.style.left = Math.min(p.x, drag.x) + 'px';
    box.style.top = Math.min(p.y, drag.y) + 'px';
    box.style.width = Math.abs(p.x - drag.x) + 'px';
    box.style.height = Math.abs(p.y - drag.y) + 'px';
  });
  window.addEventListener('mouseup', function (e) {
    if (!drag) return;
    var p = local(e), start = drag;
    drag = null;
    box.style.display = 'none';
    var w = Math.abs(p.x - start.x), h = Math.abs(p.y - start.y);
    if (w < 5 && h < 5) {
      mode = mode === 'a' ? 'b' : 'a';
      update();
      return;
    }
    // Stage pixels at this zoom -> zoom 1 pixels, then fit the region in the viewport.
    var x = Math.min(p.x, start.x) / level, y = Math.min(p.y, start.y) / level;
    var z = Math.min(viewport.clientWidth / (w / level), viewport.clientHeight / (h / level));
    setZoom(z, 0, 0);
    viewport.scrollLeft = x * level;
    viewport.scrollTop = y * level;
  });

  document.querySelectorAll('figure[data-image]').forEach(function (f) {
    f.addEventListener('click', function () {
      selA.value = f.getAttribute('data-image');
      mode = 'wipe';
      update();
      var section = $('compare');
      if (section && section.scrollIntoView) section.scrollIntoView({ behavior: 'smooth', block: 'start' });
    });
  });

  var table = $('results');
  if (table && table.tHead) {
    Array.prototype.forEach.call(table.tHead.rows[0].cells, function (th, col) {
      th.addEventListener('click', function () {
        var body = table.tBodies[0], rows = Array.prototype.slice.call(body.rows);
        var dir = th.getAttribute('data-dir') === 'asc' ? -1 : 1;
        th.setAttribute('data-dir', dir > 0 ? 'asc' : 'desc');
        rows.sort(function (r1, r2) {
          var a = r1.cells[col].getAttribute('data-value'), b = r2.cells[col].getAttribute('data-value');
          var x = parseFloat(a), y = parseFloat(b);
          if (!isNaN(x) && !isNaN(y)) return (x - y) * dir;
          if (isNaN(x) !== isNaN(y)) return isNaN(x) ? 1 : -1;
          return String(a).localeCompare(String(b)) * dir;
        });
        rows.forEach(function (r) { body.appendChild(r); });
      });
    });
  }
})();
)JS";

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
        im.id, it - all.begin(), Escape(im.file), width, height, Escape(im.name),
        Escape(im.caption));
  }
  html += "</div>\n";
  return html;
}

}  // namespace

// ---- public ------------------------------------------------------------------------------

std::filesystem::path DefaultReferenceCache(const std::filesystem::path& out) {
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  if (xdg && *xdg) return std::filesystem::path(xdg) / "adaptrace";
  const char* home = std::getenv("HOME");
  if (home && *home) return std::filesystem::path(home) / ".cache" / "adaptrace";
  std::filesystem::path folder = std::filesystem::absolute(out).lexically_normal();
  if (folder.filename().empty()) folder = folder.parent_path();
  return folder.parent_path() / ".adaptrace-cache";
}

void PrepareReportFolder(const std::filesystem::path& dir) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error || !std::filesystem::is_directory(dir))
    throw InputError(fmt::format("--out {}: cannot create the folder{}", dir.string(),
                                 error ? ": " + error.message() : ""));
  CheckWritable(dir / "index.html");
}

std::string CompareSummaryText(const CompareReport& report, const std::filesystem::path& dir) {
  const CompareReference& ref = report.reference;
  std::string text;
  if (ref.cached)
    text += fmt::format("adaptrace: reference: cached, loaded from {} ({})\n",
                        ref.cache_file.string(), ref.description);
  else
    text += fmt::format(
        "adaptrace: reference: rendered in {} ({}){}\n", FormatSeconds(ref.seconds),
        ref.description,
        ref.cache_file.empty() ? ", no cache" : ", saved to " + ref.cache_file.string());
  size_t label_width = 0;
  for (const PlannedRun& run : report.plan.runs)
    label_width = std::max(label_width, run.run.label.size());
  for (size_t i = 0; i < report.results.size(); ++i) {
    const MethodResult& r = report.results[i];
    const auto speedup = Speedup(report, i);
    text += fmt::format(
        "  ({}) {:<{}} {:>10} {:>9} {:>12} rays {:>8.1f}/px  relMSE {:<10} PSNR {:<6} SSIM "
        "{:.4f}\n",
        report.plan.runs[i].letter, report.plan.runs[i].run.label, label_width,
        FormatSeconds(r.seconds), speedup ? fmt::format("{:.2f}x", *speedup) : std::string(),
        r.counts.rays.total(), r.rays_per_pixel, Sci(r.errors.rel_mse),
        std::isfinite(r.errors.psnr) ? fmt::format("{:.2f}", r.errors.psnr) : std::string("inf"),
        r.errors.ssim);
  }
  const size_t images =
      2 * report.results.size() + 1 + (report.plan.layout == CompareLayout::kCombination ? 1 : 0);
  text += fmt::format(
      "adaptrace: wrote {} (and results.json, results.csv, reference.exr, {} PNG images)\n",
      (dir / "index.html").string(), images);
  return text;
}

std::string FormatSeconds(double seconds) {
  if (seconds >= 1) return fmt::format("{:.2f} s", seconds);
  if (seconds >= 0.01) return fmt::format("{:.3f} s", seconds);
  return fmt::format("{:.2g} s", seconds);
}

std::vector<Effect> ParseCompareEffects(const std::string& text) {
  std::vector<std::string> known;
  for (Effect e : kAllEffects) known.emplace_back(EffectName(e));
  std::vector<Effect> effects;
  size_t start = 0;
  while (true) {
    const size_t plus = text.find('+', start);
    const std::string name = text.substr(start, plus == std::string::npos ? plus : plus - start);
    const auto effect = FindEffect(name);
    if (!effect)
      throw InputError(fmt::format(
          "--effect: unknown effect \"{}\"; effects are: {} (or two joined by +, e.g. aa+glossy)",
          name, fmt::join(known, ", ")));
    effects.push_back(*effect);
    if (plus == std::string::npos) break;
    start = plus + 1;
  }
  if (effects.size() > 2)
    throw InputError(fmt::format("--effect: at most two effects can be combined, got {}", text));
  return effects;
}

ComparePlan PlanComparison(const RenderSettings& scene_settings, const CompareRequest& request) {
  if (request.effects.empty() || request.effects.size() > 2)
    throw InputError("--effect: give one effect, or two joined by +");
  return request.effects.size() == 1 ? PlanMethods(scene_settings, request)
                                     : PlanCombination(scene_settings, request);
}

double EstimatedCost(const RenderSettings& settings) {
  double cost = 1;
  for (Effect e : kAllEffects) {
    const EffectSettings& s = settings[e];
    if (s.method == Method::kBaseline) continue;
    cost *= IsAdaptive(s.method) ? 1 + s.rays / 20.0 : s.rays;
  }
  return cost;
}

double CompareProgress::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - first_).count();
}

void CompareProgress::Begin(const std::string& what) {
  if (running_) End();
  running_ = true;
  started_ = std::chrono::steady_clock::now();
  if (!enabled_) return;
  const int total = std::max(planned(), next_ + 1);
  double remaining = 0;
  for (size_t i = next_; i < planned_.size(); ++i) remaining += planned_[i];
  std::string eta = "ETA --";
  if (done_cost_ > 0) eta = "ETA " + FormatDuration(done_seconds_ / done_cost_ * remaining);
  fmt::print(stderr, "[{}/{}] {} ... {}\n", next_ + 1, total, what, eta);
  std::fflush(stderr);
}

void CompareProgress::End() {
  if (!running_) return;
  running_ = false;
  done_seconds_ +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  if (next_ < planned()) done_cost_ += planned_[next_];
  ++next_;
}

void PlanProgress(const CompareJob& job, const RenderOptions& options, CompareProgress& progress) {
  const Scene scene(job.description);
  RenderOptions reference_options = options;
  reference_options.settings = job.plan.reference_base;
  const auto cached =
      ReferenceCachePath(scene, job.plan.reference_effect, job.reference, reference_options);
  progress.Plan(!cached.empty() && std::filesystem::exists(cached)
                    ? 0
                    : EstimatedCost(ReferenceSettings(
                          job.plan.reference_base, job.plan.reference_effect, job.reference.rays)));
  for (const PlannedRun& run : job.plan.runs) progress.Plan(EstimatedCost(run.run.settings));
}

CompareReport RunComparison(const CompareJob& job, const RenderOptions& options,
                            CompareProgress* progress) {
  const Scene scene(job.description);
  CompareReport report;
  report.scene = job.scene;
  report.name = job.name;
  report.title = job.title;
  report.caption = job.caption;
  report.heatmap_caption = job.heatmap_caption;
  report.plan = job.plan;
  report.threads = options.threads;
  report.seed = options.seed;

  RenderOptions reference_options = options;
  reference_options.settings = job.plan.reference_base;
  CompareReference& reference = report.reference;
  reference.rays = job.reference.rays;
  reference.description = ReferenceDescription(job.plan, job.reference.rays);
  reference.settings =
      ReferenceSettings(job.plan.reference_base, job.plan.reference_effect, job.reference.rays);
  reference.seed = ReferenceSeed(options.seed);
  reference.cache_file =
      ReferenceCachePath(scene, job.plan.reference_effect, job.reference, reference_options);
  const bool will_load =
      !reference.cache_file.empty() && std::filesystem::exists(reference.cache_file);
  const std::string prefix = job.name.empty() ? "" : job.name + ": ";
  if (progress)
    progress->Begin(fmt::format("{}reference, {}{}", prefix, reference.description,
                                will_load ? " (cached)" : ""));
  const auto start = std::chrono::steady_clock::now();
  bool rendered = false;
  reference.image =
      ReferenceImage(scene, job.plan.reference_effect, job.reference, reference_options, &rendered);
  reference.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  reference.cached = !rendered;
  if (progress) progress->End();

  std::vector<MethodRun> runs;
  for (const PlannedRun& run : job.plan.runs) runs.push_back(run.run);
  report.results = CompareMethods(scene, runs, reference.image, options,
                                  [&](int, int, const std::string& label) {
                                    if (progress) progress->Begin(prefix + label);
                                  });
  if (progress) progress->End();
  WriteCompareReport(job.out, report);
  return report;
}

std::optional<double> Speedup(const CompareReport& report, size_t run) {
  if (report.plan.layout != CompareLayout::kMethods) return std::nullopt;
  const Effect effect = report.plan.effects[0];
  for (size_t i = 0; i < report.results.size(); ++i)
    if (report.plan.runs[i].run.settings[effect].method == Method::kUniform)
      return report.results[i].seconds / report.results[run].seconds;
  return std::nullopt;
}

nlohmann::ordered_json CompareResultsJson(const CompareReport& report) {
  Json json;
  json["scene"] = report.scene;
  if (!report.name.empty()) json["name"] = report.name;
  json["title"] = PageTitle(report);
  json["layout"] = report.plan.layout == CompareLayout::kMethods ? "methods" : "combination";
  json["effect"] = EffectsName(report.plan);
  Json effects = Json::array();
  for (Effect e : report.plan.effects) effects.push_back(std::string(EffectName(e)));
  json["effects"] = effects;
  const Image& image = report.reference.image;
  json["width"] = image.width;
  json["height"] = image.height;
  json["threads"] = report.threads;
  json["seed"] = report.seed;
  const CompareReference& ref = report.reference;
  Json reference;
  reference["description"] = ref.description;
  reference["effect"] = std::string(EffectName(report.plan.reference_effect));
  reference["method"] = std::string(
      MethodName(report.plan.reference_effect, ref.settings[report.plan.reference_effect].method));
  reference["rays"] = ref.rays;
  reference["settings"] = SettingsSummary(ref.settings);
  reference["seed"] = ref.seed;
  reference["time_s"] = ref.seconds;
  reference["cached"] = ref.cached;
  reference["cache_file"] = ref.cache_file.string();
  reference["image"] = "reference.png";
  reference["exr"] = "reference.exr";
  json["reference"] = reference;
  std::optional<std::string> uniform;
  for (size_t i = 0; i < report.results.size() && !uniform; ++i)
    if (report.plan.layout == CompareLayout::kMethods &&
        report.plan.runs[i].run.settings[report.plan.effects[0]].method == Method::kUniform)
      uniform = report.plan.runs[i].run.label;
  json["speedup_baseline"] = uniform ? Json(*uniform) : Json(nullptr);
  Json runs = Json::array();
  for (size_t i = 0; i < report.results.size(); ++i) runs.push_back(RunJson(report, i));
  json["runs"] = runs;
  if (report.plan.layout == CompareLayout::kCombination) {
    json["combined_heatmap"] = kCombinedFile;
    json["combined_heatmap_caption"] =
        CombinedMapCaption(report.plan.effects[0], report.plan.effects[1]);
  }
  return json;
}

std::string CompareResultsCsv(const CompareReport& report) {
  const auto field = [](const Json& value) -> std::string {
    if (value.is_null()) return "";
    if (value.is_string()) {
      const std::string text = value.get<std::string>();
      if (text.find_first_of(",\"\n") == std::string::npos) return text;
      std::string quoted = "\"";
      for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
      return quoted + "\"";
    }
    if (value.is_number_float()) return Exact(value.get<double>());
    return value.dump();
  };
  std::string csv;
  for (size_t i = 0; i < report.results.size(); ++i) {
    Json row = RunJson(report, i);
    // PSNR is infinite (JSON null) when a run equals the reference: "inf" in the CSV.
    if (!std::isfinite(report.results[i].errors.psnr))
      row["psnr"] = Exact(report.results[i].errors.psnr);
    if (i == 0) {
      std::vector<std::string> keys;
      for (const auto& item : row.items()) keys.push_back(item.key());
      csv += fmt::format("{}\n", fmt::join(keys, ","));
    }
    std::vector<std::string> values;
    for (const auto& item : row.items()) values.push_back(field(item.value()));
    csv += fmt::format("{}\n", fmt::join(values, ","));
  }
  if (report.results.empty()) csv = "letter,label\n";
  return csv;
}

std::string CompareReportHtml(const CompareReport& report) {
  const int width = report.reference.image.width, height = report.reference.image.height;
  const int scale = DisplayScale(width);
  const std::vector<PageImage> renders = PageImages(report, false);
  const std::vector<PageImage> heatmaps = PageImages(report, true);
  std::vector<PageImage> all = renders;
  all.insert(all.end(), heatmaps.begin(), heatmaps.end());
  const std::string title = PageTitle(report);

  std::string html = fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
      "<link rel=\"icon\" "
      "href=\"data:,\">\n<title>{}</title>\n<style>{}</style>\n</head>\n<body>\n",
      Escape(title), kPageCss);
  html += fmt::format("<h1>{}</h1>\n", Escape(title));
  html += fmt::format(
      "<p class=\"meta\">Scene <code>{}</code>, {} \u00d7 {} pixels, {}, seed {}; "
      "compared effect{}: {}.</p>\n",
      Escape(report.scene), width, height,
      report.threads > 0
          ? fmt::format("{} thread{}", report.threads, report.threads == 1 ? "" : "s")
          : std::string("threads: all cores"),
      report.seed, report.plan.effects.size() > 1 ? "s" : "", Escape(EffectsTitle(report.plan)));
  html += fmt::format(
      "<p class=\"meta\">Reference: {} ({}), {}{}. Errors are measured against it; speedup is "
      "{}.</p>\n",
      Escape(report.reference.description), Escape(SettingsSummary(report.reference.settings)),
      FormatSeconds(report.reference.seconds),
      report.reference.cached ? " to load from the cache" : " to render",
      report.plan.layout == CompareLayout::kMethods
          ? "the uniform run's time divided by the run's time"
          : "not given: a combination has no uniform run");
  if (!report.caption.empty())
    html += fmt::format("<p class=\"caption\">{}</p>\n", Escape(report.caption));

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
    html += fmt::format("<p class=\"caption\">{}{}</p>\n", Escape(legend),
                        report.heatmap_caption.empty() ? "" : " " + Escape(report.heatmap_caption));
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
      width * scale, height * scale, Escape(second.file), Escape(second.name), Escape(first.file),
      Escape(first.name));
  html += "<p id=\"compare-status\"></p>\n</section>\n";

  html +=
      "<h2 id=\"files\">Files</h2>\n<p class=\"files\">"
      "<a href=\"results.json\">results.json</a><a href=\"results.csv\">results.csv</a>"
      "<a href=\"reference.exr\">reference.exr</a><a href=\"reference.png\">reference.png</a>"
      "</p>\n";
  html += fmt::format("<script type=\"application/json\" id=\"compare-data\">{}</script>\n", safe);
  html += fmt::format("<script>{}</script>\n</body>\n</html>\n", kPageScript);
  return html;
}

namespace {

// The film with the per-pixel counts of `effects` only: the combined map of a combination
// shows the compared effects, not the scene's constant ones (figure 11's 4 shadow samples
// per point would paint every lit pixel green).
Film OnlyEffects(const Film& film, const std::vector<Effect>& effects) {
  std::array<bool, kEffectCount> tracked{};
  for (Effect e : effects) tracked[static_cast<int>(e)] = film.tracks(e);
  Film only(film.width(), film.height(), tracked);
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) {
      PixelCounts counts;
      counts.rays = film.rays(x, y);
      for (Effect e : effects)
        if (film.tracks(e)) counts.effect(e) = film.effect(e, x, y);
      only.Set(x, y, film.colour(x, y), counts);
    }
  return only;
}

Image CompareHeatmap(const CompareReport& report, size_t run) {
  const MethodResult& r = report.results[run];
  const RenderSettings& settings = report.plan.runs[run].run.settings;
  const Effect first = report.plan.effects[0];
  if (report.plan.layout == CompareLayout::kMethods)
    return EffectHeatmapOverlay(r.film, first, settings[first]);
  return CombinedHeatmap(OnlyEffects(r.film, report.plan.effects), settings);
}

}  // namespace

void WriteCompareReport(const std::filesystem::path& dir, const CompareReport& report) {
  if (report.results.size() != report.plan.runs.size())
    throw std::logic_error("WriteCompareReport: one result per planned run expected");
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) throw InputError(fmt::format("cannot create {}: {}", dir.string(), error.message()));
  for (size_t i = 0; i < report.results.size(); ++i) {
    const PlannedRun& run = report.plan.runs[i];
    WritePng(dir / ImageFile(run), report.results[i].image);
    WritePng(dir / HeatmapFile(run), CompareHeatmap(report, i));
  }
  if (report.plan.layout == CompareLayout::kCombination && !report.results.empty())
    WritePng(dir / kCombinedFile, CompareHeatmap(report, report.results.size() - 1));
  WritePng(dir / "reference.png", report.reference.image);
  WriteExr(dir / "reference.exr", report.reference.image);
  WriteFileAtomically(dir / "results.json", CompareResultsJson(report).dump(2) + "\n");
  WriteFileAtomically(dir / "results.csv", CompareResultsCsv(report));
  WriteFileAtomically(dir / "index.html", CompareReportHtml(report));
}

// ---- gallery -----------------------------------------------------------------------------

std::string GalleryHtml(const std::vector<GalleryEntry>& entries, double seconds) {
  std::string html = fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
      "<link rel=\"icon\" href=\"data:,\">\n<title>adaptrace: the paper's figures</title>\n"
      "<style>{}\n"
      ".cards {{ display: grid; gap: 18px; grid-template-columns: repeat(auto-fill, minmax(360px, "
      "1fr)); }}\n"
      "article.figure {{ background: #fff; border: 1px solid #ddd; padding: 10px; }}\n"
      "article.figure img {{ display: block; width: 100%; height: auto; }}\n"
      "article.figure h2 {{ border: 0; margin: 0.4em 0 0.2em; font-size: 1.1em; }}\n"
      "article.figure p {{ font-size: 0.9em; margin: 0.3em 0; }}\n"
      "</style>\n</head>\n<body>\n"
      "<h1>The paper's figures, regenerated</h1>\n"
      "<p class=\"meta\">Each card links the figure's full comparison: images, heatmaps, "
      "results table, plots and a compare view. Generated by <code>adaptrace figures</code> "
      "in {}.</p>\n<div class=\"cards\">\n",
      kPageCss, FormatDuration(seconds));
  for (const GalleryEntry& e : entries) {
    const std::string href = e.name + "/index.html";
    html += fmt::format(
        "<article class=\"figure\" id=\"{0}\"><a href=\"{1}\"><img src=\"{2}\" width=\"{3}\" "
        "height=\"{4}\" alt=\"{5}\"></a>\n<h2><a href=\"{1}\">{5}</a></h2>\n<p>{6}</p>\n",
        Escape(e.name), Escape(href), Escape(e.thumbnail), e.width, e.height, Escape(e.title),
        Escape(e.caption));
    if (e.summary.contains("runs")) {
      html += "<table class=\"summary\"><tbody>\n";
      for (const auto& run : e.summary["runs"]) {
        const auto number = [&](const char* key, const char* format) -> std::string {
          if (!run.contains(key) || run[key].is_null()) return "\u2014";
          return fmt::format(fmt::runtime(format), run[key].get<double>());
        };
        html += fmt::format(
            "<tr class=\"run\"><td>({})</td><td>{}</td><td class=\"num\">{}</td>"
            "<td class=\"num\">relMSE {}</td><td class=\"num\">{}</td></tr>\n",
            Escape(run.value("letter", "")), Escape(run.value("caption", "")),
            FormatSeconds(run.value("time_s", 0.0)), number("relmse", "{:.2e}"),
            number("speedup", "{:.1f}\u00d7"));
      }
      html += "</tbody></table>\n";
    }
    html += "</article>\n";
  }
  html += "</div>\n</body>\n</html>\n";
  return html;
}

void WriteGallery(const std::filesystem::path& dir, const std::vector<GalleryEntry>& entries,
                  double seconds) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) throw InputError(fmt::format("cannot create {}: {}", dir.string(), error.message()));
  Json json;
  json["time_s"] = seconds;
  Json figures = Json::array();
  for (const GalleryEntry& e : entries)
    figures.push_back({{"name", e.name},
                       {"title", e.title},
                       {"caption", e.caption},
                       {"page", e.name + "/index.html"},
                       {"thumbnail", e.thumbnail},
                       {"results", e.summary}});
  json["figures"] = figures;
  WriteFileAtomically(dir / "figures.json", json.dump(2) + "\n");
  WriteFileAtomically(dir / "index.html", GalleryHtml(entries, seconds));
}

}  // namespace adaptrace
