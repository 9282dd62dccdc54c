#pragma once
// The words of the report, as the paper's captions say them: effect names, what N counts,
// each method's caption, the combined map's colours, and a one-line summary of settings.

#include <adaptrace/scene/render_settings.h>

#include <string>

namespace adaptrace {

// "antialiasing", "soft shadows", ...: the effect in a title.
std::string EffectTitle(Effect e);

// What N counts: "rays per pixel", "shadow rays per point", ...
std::string RaysPhrase(Effect e);

// The caption of a run of one effect's method, as figures 3, 5, 7 and 8 of the paper:
// "No antialiasing", "256 rays per pixel", "TUM".
std::string MethodCaption(Effect e, Method m, int rays);

// "antialiasing TUM", "adaptive glossiness", "soft shadowing FPM": the phrases of the
// captions of figures 11 and 12.
std::string EffectMethodPhrase(Effect e, Method m);

// The effect's colour in the heatmaps: "Red" for aa, "Green" for shadows, ...
std::string ColourName(Effect e);

// The caption of a combination's combined heatmap (figure 11d).
std::string CombinedMapCaption(Effect a, Effect b);

// Every effect that is on: "aa tum 256 eps 0.05, shadows uniform 4".
std::string SettingsSummary(const RenderSettings& settings);

}  // namespace adaptrace
