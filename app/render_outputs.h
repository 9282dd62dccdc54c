#pragma once
// The files one `adaptrace render` writes, known before it renders: each output with the
// option that names it, so that two outputs naming the same file are refused up front.

#include <adaptrace/scene/render_settings.h>

#include <optional>
#include <string>
#include <vector>

namespace adaptrace::cli {

struct OutputFile {
  std::string option;  // "-o", "--exr", "--stats", "--heatmap"
  std::string path;
};

// One heatmap file: an effect's map or overlay, or the combined map (no effect).
struct HeatmapFile {
  std::string path;
  std::optional<Effect> effect;
  bool overlay = false;
  bool error = false;  // the auto methods' error estimate (FILE-error.png)
};

// --heatmap FILE: for each effect that is on, FILE-<effect>.png and FILE-<effect>-overlay.png,
// plus FILE-combined.png and, when an auto method estimates the error, FILE-error.png; with
// --heatmap-effect E, just FILE.png and FILE-overlay.png for E.
std::vector<HeatmapFile> PlanHeatmaps(const std::string& heatmap, const std::string& only_effect,
                                      const RenderSettings& settings);

// Throws InputError when two outputs are the same file (the same path once resolved, or
// two names of one existing file), naming both options. Character devices such as
// /dev/null may be named more than once.
void CheckDistinctOutputs(const std::vector<OutputFile>& outputs);

// Says "adaptrace: wrote PATH" on stdout, or on stderr when PATH is stdout itself ("-", or
// the file stdout is open on), so that what was written there is not followed by it.
void ReportWritten(const std::string& path);

// "out.png" + "-aa" -> "out-aa.png"
std::string WithSuffix(const std::string& path, const std::string& suffix);

}  // namespace adaptrace::cli
