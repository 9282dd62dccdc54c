#pragma once
// What a render, a comparison or a mesh will allocate, estimated before anything is, and a
// refusal with the breakdown when it does not fit in the memory this machine has free.
//
// The estimates follow the buffers the code actually keeps (film.h, image.h, heatmaps.h,
// method_comparison.h, accelerator.cpp), a little on the generous side; they are not a
// limit on what the operating system may give, only a way to fail clearly instead of being
// killed hours later.

#include <adaptrace/scene/scene_description.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace adaptrace {

struct MemoryEstimate {
  struct Item {
    std::string what;  // "film", "meshes and BVH", ...
    double bytes = 0;
  };
  std::vector<Item> items;

  void Add(std::string what, double bytes);
  double Total() const;
  // "3.2 GiB (film 2.1 GiB, EXR 1.1 GiB)"
  std::string Describe() const;
};

// Bytes one triangle of a mesh costs once loaded and built: our positions, normals and
// indices, Embree's copies and its BVH (high quality, with spatial splits), and the mesh
// loader's transient copy. Generous: tools/load-test-10m.sh peaks at 1.24 GiB for 10M
// triangles and 5M vertices (133 bytes per triangle all in, docs/benchmarks.md); this says
// 1.8 GiB.
inline constexpr double kMeshBytesPerTriangle = 160;
inline constexpr double kMeshBytesPerVertex = 48;

// Memory a mesh of this size needs (description + Embree + BVH).
double MeshBytes(size_t vertices, size_t triangles);

// Memory a scene's geometry needs once its accelerator is built (meshes dominate).
double SceneGeometryBytes(const SceneDescription& scene);

// Number of effects whose per-pixel counts a render with `settings` keeps.
int TrackedEffects(const RenderSettings& settings);

// One `adaptrace render`: film, its image copy, the PNG, EXR and heatmap outputs, geometry.
struct RenderOutputs {
  bool png = true;
  bool exr = false;
  bool heatmaps = false;
};
MemoryEstimate EstimateRender(const SceneDescription& scene, const RenderSettings& settings,
                              const RenderOutputs& outputs);

// One comparison (`adaptrace compare`, one figure of `adaptrace figures`): the scene's copy
// and geometry, the reference (rendered or loaded from the cache), and, for each of `runs`
// runs, the film and image kept for the report, at the scene's image size.
MemoryEstimate EstimateComparison(const SceneDescription& scene, const RenderSettings& settings,
                                  int runs);

// MemAvailable of /proc/meminfo, in bytes, or nothing when the text has none.
std::optional<uint64_t> ParseMemAvailable(std::string_view meminfo);

// "2G", "512M", "64K", "1000000" (bytes; K, M, G, T are powers of 1024), or nothing.
std::optional<uint64_t> ParseByteCount(std::string_view text);

// What a command may plan to allocate, and where that number came from (for messages).
struct MemoryBudget {
  uint64_t bytes = 0;
  std::string source;  // "--memory-limit", "ADAPTRACE_MEMORY_LIMIT", "half of MemAvailable ..."
};

// Without a limit a command may plan for this share of MemAvailable: the machine may be
// shared, and the estimates do not count what the rest of the process and the system use.
inline constexpr double kDefaultMemoryShare = 0.5;

// The budget without a limit: kDefaultMemoryShare of MemAvailable in `meminfo` (the text
// of /proc/meminfo), else of `physical_bytes` (0 = unknown: no limit).
MemoryBudget DefaultMemoryBudget(std::string_view meminfo, uint64_t physical_bytes);

// The budget now: the --memory-limit given to SetMemoryLimit, else ADAPTRACE_MEMORY_LIMIT
// (bytes, or with a K, M, G, T suffix), else DefaultMemoryBudget of this machine. Throws
// InputError for an unreadable ADAPTRACE_MEMORY_LIMIT.
MemoryBudget CurrentMemoryBudget();
// CurrentMemoryBudget().bytes.
uint64_t AvailableMemory();
// Sets (or with nothing, clears) the command line's limit, which wins over the environment.
void SetMemoryLimit(std::optional<uint64_t> bytes);

// Throws InputError "`what`: error: not enough memory: this needs about X GiB (breakdown),
// but the memory budget is Y GiB (its source); ... --memory-limit ... ADAPTRACE_MEMORY_LIMIT"
// when the estimate exceeds the budget.
void CheckMemory(const MemoryEstimate& estimate, const std::string& what,
                 const MemoryBudget& budget = CurrentMemoryBudget());

// "1.5 GiB", "320.0 MiB", "12.0 KiB"
std::string FormatBytes(double bytes);

}  // namespace adaptrace
