// Throughput of the whole renderer against raw Embree for the same rays.
//
//   build/adaptrace_bench --benchmark_counters_tabular=true
//
// Renderer/<scene>/<threads>: Render() end to end (camera packets, shading, shadow and
//   reflection rays), rays/s counted from the film.
// RawEmbree/<scene>/<threads>: exactly the rays Render() shoots (recorded once, replayed:
//   packets as packets, single rays as single rays) traced with no shading at all, rays/s.
// CameraRays{Single,Packet}/<scene>: camera rays alone, one at a time vs 8-wide packets.
// The ratio Renderer / RawEmbree is the share of Embree throughput the renderer keeps.

#include <adaptrace/builtin_scenes.h>
#include <adaptrace/integrator.h>
#include <adaptrace/renderer.h>
#include <benchmark/benchmark.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <map>
#include <memory>

namespace adaptrace {
namespace {

const char* const kScenes[] = {"default", "bigmesh"};

const Scene& CachedScene(int index) {
  static std::map<int, std::unique_ptr<Scene>> cache;
  auto& slot = cache[index];
  if (!slot) slot = std::make_unique<Scene>(MakeBuiltinScene(kScenes[index]));
  return *slot;
}

void BM_Renderer(benchmark::State& state) {
  const Scene& scene = CachedScene(static_cast<int>(state.range(0)));
  RenderOptions options;
  options.threads = static_cast<int>(state.range(1));
  uint64_t rays = 0;
  for (auto _ : state) {
    const RenderResult result = Render(scene, options);
    rays += result.rays().total();
    benchmark::DoNotOptimize(result.film.colour(0, 0));
  }
  state.counters["rays"] = benchmark::Counter(static_cast<double>(rays) / state.iterations());
  state.counters["rays_per_s"] =
      benchmark::Counter(static_cast<double>(rays), benchmark::Counter::kIsRate);
  state.SetLabel(kScenes[state.range(0)]);
}

// The rays one render of the scene shoots, recorded once (one thread) and cached.
const Accelerator::RayLog& RecordedRays(int index) {
  static std::map<int, std::unique_ptr<Accelerator::RayLog>> cache;
  auto& slot = cache[index];
  if (!slot) {
    slot = std::make_unique<Accelerator::RayLog>();
    RenderOptions options;
    options.threads = 1;
    Accelerator::SetThreadRayLog(slot.get());
    Render(CachedScene(index), options);
    Accelerator::SetThreadRayLog(nullptr);
  }
  return *slot;
}

// Exactly the rays Render() shoots (packets as packets), traced with no shading at all.
void BM_RawEmbree(benchmark::State& state) {
  const Scene& scene = CachedScene(static_cast<int>(state.range(0)));
  const Accelerator::RayLog& log = RecordedRays(static_cast<int>(state.range(0)));
  tbb::task_arena arena(static_cast<int>(state.range(1)));
  uint64_t rays = 0;
  for (auto _ : state) {
    std::atomic<size_t> hits{0};
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, 1000, 10), [&](const auto& r) {
        hits += scene.accelerator().Replay(log, r.begin(), r.end());
      });
    });
    benchmark::DoNotOptimize(hits.load());
    rays += log.size();
  }
  state.counters["rays"] = benchmark::Counter(static_cast<double>(log.size()));
  state.counters["rays_per_s"] =
      benchmark::Counter(static_cast<double>(rays), benchmark::Counter::kIsRate);
  state.SetLabel(kScenes[state.range(0)]);
}

void BM_CameraRays(benchmark::State& state, bool packets) {
  const Scene& scene = CachedScene(static_cast<int>(state.range(0)));
  const Camera& camera = scene.camera();
  constexpr int kPacket = Accelerator::kPacketSize;
  uint64_t rays = 0;
  int hits = 0;
  Ray batch[kPacket];
  for (auto _ : state) {
    for (int y = 0; y < camera.height(); ++y)
      for (int x0 = 0; x0 < camera.width(); x0 += kPacket) {
        const int n = std::min(kPacket, camera.width() - x0);
        for (int i = 0; i < n; ++i) batch[i] = camera.GenerateRay({{x0 + i + 0.5f, y + 0.5f}});
        if (packets) {
          hits += scene.accelerator().IntersectPacketRaw(batch, n);
        } else {
          for (int i = 0; i < n; ++i) hits += scene.accelerator().IntersectRaw(batch[i]);
        }
        rays += n;
      }
  }
  benchmark::DoNotOptimize(hits);
  state.counters["rays_per_s"] =
      benchmark::Counter(static_cast<double>(rays), benchmark::Counter::kIsRate);
  state.SetLabel(kScenes[state.range(0)]);
}

void SceneAndThreads(benchmark::internal::Benchmark* b) {
  for (int scene = 0; scene < 2; ++scene)
    for (int threads : {1, 2}) b->Args({scene, threads});
  b->Unit(benchmark::kMillisecond)->UseRealTime();
}

BENCHMARK(BM_Renderer)->Apply(SceneAndThreads);
BENCHMARK(BM_RawEmbree)->Apply(SceneAndThreads);
BENCHMARK_CAPTURE(BM_CameraRays, Single, false)->DenseRange(0, 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_CameraRays, Packet, true)->DenseRange(0, 1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace adaptrace

BENCHMARK_MAIN();
