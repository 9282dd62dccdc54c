#include "render_outputs.h"

#include <adaptrace/util/errors.h>
#include <fmt/format.h>
#include <sys/stat.h>

#include <cstdio>
#include <filesystem>

namespace adaptrace::cli {

void ReportWritten(const std::string& path) {
  struct stat out {
  }, written{};
  const bool is_stdout =
      path == "-" || (fstat(fileno(stdout), &out) == 0 && stat(path.c_str(), &written) == 0 &&
                      out.st_dev == written.st_dev && out.st_ino == written.st_ino);
  fmt::print(is_stdout ? stderr : stdout, "adaptrace: wrote {}\n", path);
}

std::string WithSuffix(const std::string& path, const std::string& suffix) {
  const std::filesystem::path p(path);
  return (p.parent_path() / (p.stem().string() + suffix + p.extension().string())).string();
}

std::vector<HeatmapFile> PlanHeatmaps(const std::string& heatmap, const std::string& only_effect,
                                      const RenderSettings& settings) {
  std::vector<HeatmapFile> files;
  if (heatmap.empty()) return files;
  for (Effect e : kAllEffects) {
    if (settings[e].method == Method::kBaseline) continue;
    if (!only_effect.empty() && EffectName(e) != only_effect) continue;
    const std::string base =
        only_effect.empty() ? WithSuffix(heatmap, fmt::format("-{}", EffectName(e))) : heatmap;
    files.push_back({base, e, false});
    files.push_back({WithSuffix(base, "-overlay"), e, true});
  }
  if (only_effect.empty()) files.push_back({WithSuffix(heatmap, "-combined"), std::nullopt, false});
  if (only_effect.empty() && UsesPixelAuto(settings))
    files.push_back({WithSuffix(heatmap, "-error"), std::nullopt, false, true});
  return files;
}

namespace {
// The file a path names: symlinks followed (also dangling ones: the write would create
// their target), "." and ".." folded.
std::filesystem::path Resolved(const std::string& path) {
  std::error_code error;
  std::filesystem::path p = std::filesystem::absolute(path, error);
  for (int hops = 0; hops < 40 && std::filesystem::is_symlink(p, error); ++hops) {
    const std::filesystem::path target = std::filesystem::read_symlink(p, error);
    if (error) break;
    p = target.is_absolute() ? target : p.parent_path() / target;
  }
  const std::filesystem::path resolved = std::filesystem::weakly_canonical(p, error);
  return error ? p.lexically_normal() : resolved;
}

bool SameFile(const std::string& a, const std::string& b) {
  std::error_code error;
  // A character device (/dev/null) takes any number of writes: no clash.
  if (std::filesystem::is_character_file(Resolved(a), error)) return false;
  if (Resolved(a) == Resolved(b)) return true;
  // Hard links: two names, one file.
  return std::filesystem::exists(a, error) && std::filesystem::exists(b, error) &&
         std::filesystem::equivalent(a, b, error);
}
}  // namespace

void CheckDistinctOutputs(const std::vector<OutputFile>& outputs) {
  for (size_t i = 0; i < outputs.size(); ++i)
    for (size_t j = i + 1; j < outputs.size(); ++j) {
      const OutputFile &a = outputs[i], &b = outputs[j];
      if (!SameFile(a.path, b.path)) continue;
      const auto name = [](const OutputFile& f) {
        return f.option == "--heatmap" ? fmt::format("--heatmap (which writes {})", f.path)
                                       : fmt::format("{} {}", f.option, f.path);
      };
      throw InputError(fmt::format(
          "{} and {} are the same file: one output would overwrite the other; give each its own "
          "name",
          name(a), name(b)));
    }
}

}  // namespace adaptrace::cli
