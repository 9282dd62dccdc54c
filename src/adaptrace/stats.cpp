#include <adaptrace/errors.h>
#include <adaptrace/stats.h>
#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <fstream>

namespace adaptrace {

namespace {
double MraysPerSecond(const RenderResult& result) {
  return result.seconds > 0 ? static_cast<double>(result.rays.total()) / result.seconds / 1e6 : 0;
}
}  // namespace

nlohmann::json RenderStatsJson(const SceneDescription& scene, const RenderOptions& options,
                               const RenderResult& result) {
  const RayCounts& rays = result.rays;
  nlohmann::json stats;
  stats["scene"] = scene.name;
  stats["image"] = {{"width", result.film.width()}, {"height", result.film.height()}};
  stats["seed"] = options.seed;
  stats["threads"] = result.threads;
  stats["time_s"] = result.seconds;
  stats["rays"] = {{"camera", rays.camera},         {"shadow", rays.shadow},
                   {"reflection", rays.reflection}, {"refraction", rays.refraction},
                   {"total", rays.total()}};
  stats["mrays_per_s"] = MraysPerSecond(result);
  stats["settings"] = {{"max_depth", scene.max_depth},
                       {"tile_size", options.tile_size},
                       {"width", scene.image.width},
                       {"height", scene.image.height},
                       {"seed", options.seed}};
  return stats;
}

std::string RenderSummary(const RenderResult& result) {
  const RayCounts& r = result.rays;
  std::string kinds = fmt::format("{} camera + {} shadow", r.camera, r.shadow);
  if (r.reflection) kinds += fmt::format(" + {} reflection", r.reflection);
  if (r.refraction) kinds += fmt::format(" + {} refraction", r.refraction);
  return fmt::format("{}x{} in {:.3f} s on {} threads: {} = {} rays, {:.2f} Mrays/s",
                     result.film.width(), result.film.height(), result.seconds, result.threads,
                     kinds, r.total(), MraysPerSecond(result));
}

void WriteFileAtomically(const std::filesystem::path& path, const std::string& text) {
  static std::atomic<unsigned> counter{0};
  const std::filesystem::path temp =
      path.parent_path() / fmt::format(".{}.tmp-{}-{}", path.filename().string(), getpid(), counter++);
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(fmt::format("cannot write {}: {}", path.string(), std::strerror(errno)));
    out << text;
    out.close();
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(temp, ignored);
      throw InputError(fmt::format("cannot write {}: write failed", path.string()));
    }
  }
  std::error_code error;
  std::filesystem::rename(temp, path, error);
  if (error) {
    std::filesystem::remove(temp, error);
    throw InputError(fmt::format("cannot write {}: {}", path.string(), error.message()));
  }
}

}  // namespace adaptrace
