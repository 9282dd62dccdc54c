#include <adaptrace/render/ray_counts.h>
#include <adaptrace/util/errors.h>
#include <adaptrace/util/image.h>
#include <adaptrace/util/memory_budget.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace adaptrace {

namespace {

// Per pixel, following film.h, image.h and image_io.cpp.
constexpr double kFilmBytesPerPixel = sizeof(Rgb) + sizeof(BasicRayCounts<uint32_t>);
constexpr double kFilmBytesPerEffect = sizeof(BasicEffectCounts<uint32_t>);
constexpr int kRayLayers = 5;            // rays.camera, .shadow, .reflection, .refraction, .total
constexpr int kEffectLayers = 3;         // effect.<e>.rays, .points, .refined
constexpr double kPngBytesPerPixel = 8;  // 8-bit RGB plus the encoder's buffers
// A heatmap and its overlay (float RGB each) and the PNG of one of them at a time.
constexpr double kHeatmapBytesPerPixel = 2 * sizeof(Rgb) + kPngBytesPerPixel;
// SSIM and the other metrics: a few float planes per pixel while a run is measured.
constexpr double kMetricsBytesPerPixel = 12 * sizeof(float);

double Pixels(const SceneDescription& scene) {
  return static_cast<double>(scene.image.width) * static_cast<double>(scene.image.height);
}

// The film with `tracked` effects' counts.
double FilmBytes(double pixels, int tracked) {
  return pixels * (kFilmBytesPerPixel + tracked * kFilmBytesPerEffect);
}

// Film::ToImage: colour plus one float layer per ray kind and three per tracked effect.
double ImageBytes(double pixels, int tracked) {
  return pixels * (sizeof(Rgb) + sizeof(float) * (kRayLayers + kEffectLayers * tracked));
}

// Bytes a mesh of the description holds (positions, normals, indices).
double MeshDescriptionBytes(size_t vertices, size_t triangles) {
  return 2.0 * sizeof(Vec3) * vertices + 3.0 * sizeof(uint32_t) * triangles;
}

double SceneDescriptionBytes(const SceneDescription& scene) {
  double bytes = 0;
  for (const TriangleMesh& mesh : scene.meshes)
    bytes += MeshDescriptionBytes(mesh.positions.size(), mesh.triangles.size());
  return bytes;
}

}  // namespace

void MemoryEstimate::Add(std::string what, double bytes) {
  if (bytes > 0) items.push_back({std::move(what), bytes});
}

double MemoryEstimate::Total() const {
  double total = 0;
  for (const Item& item : items) total += item.bytes;
  return total;
}

std::string MemoryEstimate::Describe() const {
  std::string parts;
  for (const Item& item : items) {
    if (!parts.empty()) parts += ", ";
    parts += fmt::format("{} {}", item.what, FormatBytes(item.bytes));
  }
  return fmt::format("{} ({})", FormatBytes(Total()), parts);
}

std::string FormatBytes(double bytes) {
  if (bytes >= 1 << 30) return fmt::format("{:.1f} GiB", bytes / (1 << 30));
  if (bytes >= 1 << 20) return fmt::format("{:.1f} MiB", bytes / (1 << 20));
  return fmt::format("{:.1f} KiB", bytes / (1 << 10));
}

double MeshBytes(size_t vertices, size_t triangles) {
  return kMeshBytesPerVertex * static_cast<double>(vertices) +
         kMeshBytesPerTriangle * static_cast<double>(triangles);
}

double SceneGeometryBytes(const SceneDescription& scene) {
  // The description's own mesh buffers are already allocated; Embree's copies and the BVH
  // are what building the accelerator adds.
  double bytes = 0;
  for (const TriangleMesh& mesh : scene.meshes)
    bytes += MeshBytes(mesh.positions.size(), mesh.triangles.size()) -
             MeshDescriptionBytes(mesh.positions.size(), mesh.triangles.size());
  // Spheres and quads: Embree's primitives and their BVH, about as much as a triangle each.
  bytes += kMeshBytesPerTriangle *
           static_cast<double>(scene.spheres.size() +
                               2 * (scene.quads.size() + scene.quad_lights.size()) +
                               scene.triangle_lights.size());
  return bytes;
}

int TrackedEffects(const RenderSettings& settings) {
  int tracked = 0;
  for (Effect e : kAllEffects) tracked += settings[e].method != Method::kBaseline;
  return tracked;
}

MemoryEstimate EstimateRender(const SceneDescription& scene, const RenderSettings& settings,
                              const RenderOutputs& outputs) {
  const double pixels = Pixels(scene);
  const int tracked = TrackedEffects(settings);
  MemoryEstimate estimate;
  estimate.Add("geometry and BVH", SceneGeometryBytes(scene));
  estimate.Add("film", FilmBytes(pixels, tracked));
  estimate.Add("image with count layers", ImageBytes(pixels, tracked));
  if (outputs.png) estimate.Add("PNG", pixels * kPngBytesPerPixel);
  if (outputs.exr) estimate.Add("EXR", ImageBytes(pixels, tracked));
  if (outputs.heatmaps) estimate.Add("heatmaps", pixels * kHeatmapBytesPerPixel);
  return estimate;
}

MemoryEstimate EstimateComparison(const SceneDescription& scene, const RenderSettings& settings,
                                  int runs) {
  const double pixels = Pixels(scene);
  // Each run keeps its film (heatmaps) and its image (metrics, report) until the report is
  // written; the compared effects and those the scene has on are tracked.
  const int tracked = std::min(kEffectCount, TrackedEffects(settings) + 2);
  MemoryEstimate estimate;
  estimate.Add("scene copy", SceneDescriptionBytes(scene));
  estimate.Add("geometry and BVH", SceneGeometryBytes(scene));
  // Rendered (film + image) or read from the cache (image), then kept.
  estimate.Add("reference", FilmBytes(pixels, tracked) + ImageBytes(pixels, tracked));
  estimate.Add(fmt::format("{} runs' films and images", runs),
               runs * (FilmBytes(pixels, tracked) + ImageBytes(pixels, tracked)));
  estimate.Add("metrics, PNGs and heatmaps",
               pixels * (kMetricsBytesPerPixel + kPngBytesPerPixel + kHeatmapBytesPerPixel));
  return estimate;
}

std::optional<uint64_t> ParseByteCount(std::string_view text) {
  uint64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end == text.data()) return std::nullopt;
  std::string_view suffix(end, text.data() + text.size() - end);
  int shift = 0;
  if (suffix == "K" || suffix == "k")
    shift = 10;
  else if (suffix == "M")
    shift = 20;
  else if (suffix == "G")
    shift = 30;
  else if (suffix == "T")
    shift = 40;
  else if (!suffix.empty())
    return std::nullopt;
  if (shift && value > (~uint64_t{0} >> shift)) return std::nullopt;
  return value << shift;
}

std::optional<uint64_t> ParseMemAvailable(std::string_view meminfo) {
  constexpr std::string_view kKey = "MemAvailable:";
  const size_t at = meminfo.find(kKey);
  if (at == std::string_view::npos) return std::nullopt;
  std::string_view rest = meminfo.substr(at + kKey.size());
  rest.remove_prefix(std::min(rest.find_first_not_of(" \t"), rest.size()));
  uint64_t kib = 0;
  const auto [end, error] = std::from_chars(rest.data(), rest.data() + rest.size(), kib);
  if (error != std::errc() || end == rest.data()) return std::nullopt;
  return kib * 1024;
}

namespace {
std::optional<uint64_t> command_line_limit;  // set once by the command, before any work
}  // namespace

void SetMemoryLimit(std::optional<uint64_t> bytes) { command_line_limit = bytes; }

MemoryBudget DefaultMemoryBudget(std::string_view meminfo, uint64_t physical_bytes) {
  const auto share = [](uint64_t bytes) {
    return static_cast<uint64_t>(static_cast<double>(bytes) * kDefaultMemoryShare);
  };
  if (const std::optional<uint64_t> available = ParseMemAvailable(meminfo))
    return {share(*available),
            fmt::format("half of MemAvailable {}", FormatBytes(static_cast<double>(*available)))};
  if (physical_bytes > 0)
    return {share(physical_bytes), fmt::format("half of the physical memory {}",
                                               FormatBytes(static_cast<double>(physical_bytes)))};
  return {~uint64_t{0}, "unknown memory size: no limit"};
}

MemoryBudget CurrentMemoryBudget() {
  if (command_line_limit) return {*command_line_limit, "--memory-limit"};
  if (const char* limit = std::getenv("ADAPTRACE_MEMORY_LIMIT"); limit && *limit) {
    const std::optional<uint64_t> bytes = ParseByteCount(limit);
    if (!bytes)
      throw InputError(fmt::format(
          "ADAPTRACE_MEMORY_LIMIT: expected a byte count such as 2G, 512M or 1000000, got \"{}\"",
          limit));
    return {*bytes, "ADAPTRACE_MEMORY_LIMIT"};
  }
  std::string meminfo;
  if (std::ifstream file("/proc/meminfo"); file) {
    std::stringstream text;
    text << file.rdbuf();
    meminfo = text.str();
  }
  const long pages = sysconf(_SC_PHYS_PAGES), page_size = sysconf(_SC_PAGE_SIZE);
  const uint64_t physical =
      pages > 0 && page_size > 0 ? static_cast<uint64_t>(pages) * page_size : 0;
  static_assert(kDefaultMemoryShare == 0.5, "the source texts say half");
  return DefaultMemoryBudget(meminfo, physical);
}

uint64_t AvailableMemory() { return CurrentMemoryBudget().bytes; }

void CheckMemory(const MemoryEstimate& estimate, const std::string& what,
                 const MemoryBudget& budget) {
  if (estimate.Total() <= static_cast<double>(budget.bytes)) return;
  throw InputError(
      SourceLocation{what},
      fmt::format("not enough memory: this needs about {}, but the memory budget is {} ({}); "
                  "nothing was written. To allow more, give render --memory-limit SIZE or set "
                  "ADAPTRACE_MEMORY_LIMIT=SIZE (e.g. 8G)",
                  estimate.Describe(), FormatBytes(static_cast<double>(budget.bytes)),
                  budget.source));
}

}  // namespace adaptrace
