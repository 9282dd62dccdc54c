// Throughput of the whole renderer against raw Embree for the same rays.
//
//   build/adaptrace_bench --benchmark_counters_tabular=true
//
// Renderer/<scene>/<threads>: Render() end to end (camera packets, shading, shadow and
//   reflection rays), rays/s counted from the film.
// RawEmbree/<scene>/<threads>: exactly the rays Render() shoots (recorded once, replayed:
//   packets as packets, single rays as single rays) traced with no shading at all, rays/s.
// RawEmbreeSingle/<scene>/<threads>: the same rays, every one a single-ray call.
// MinimalLoop/<scene>/<threads>: a minimal direct-lighting loop (single rays, one shadow ray
//   to the light's centre, Lambert), and MinimalLoopRaw its rays traced with no shading: the
//   share a bare shader keeps, for scale.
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

// Traces `log` again with no shading at all, on state.range(1) threads.
void ReplayRays(benchmark::State& state, const Accelerator::RayLog& log, bool single_rays) {
  const Scene& scene = CachedScene(static_cast<int>(state.range(0)));
  tbb::task_arena arena(static_cast<int>(state.range(1)));
  uint64_t rays = 0;
  for (auto _ : state) {
    std::atomic<size_t> hits{0};
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, 1000, 10), [&](const auto& r) {
        hits += scene.accelerator().Replay(log, r.begin(), r.end(), single_rays);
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

// Exactly the rays Render() shoots (packets as packets), traced with no shading at all.
void BM_RawEmbree(benchmark::State& state) {
  ReplayRays(state, RecordedRays(static_cast<int>(state.range(0))), false);
}

// The same rays, every query a single-ray call: the yardstick of issue #2's "minimal
// direct-lighting loop with single-ray calls".
void BM_RawEmbreeSingle(benchmark::State& state) {
  ReplayRays(state, RecordedRays(static_cast<int>(state.range(0))), true);
}

// The reference point: a minimal direct-lighting loop. One single-ray camera ray
// through each pixel centre, one shadow ray to the centre of the first quad light, Lambert
// shading as from a point light there; no mirror, no specular, no film, no counts.
uint64_t MinimalDirectLighting(const Scene& scene, int y0, int y1, float* sink) {
  const Camera& camera = scene.camera();
  const QuadLight& light = scene.description().quad_lights.front();
  const Vec3 centre = light.Centre(), light_normal = light.Normal();
  const float power = light.Area() / kPi;
  uint64_t rays = 0;
  float sum = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < camera.width(); ++x) {
      const Ray ray = camera.GenerateRay({{x + 0.5f, y + 0.5f}});
      SurfaceHit hit;
      ++rays;
      if (!scene.accelerator().Intersect(ray, &hit) || hit.light >= 0) continue;
      const Vec3 n = Dot(hit.geometric_normal, ray.direction) < 0 ? hit.geometric_normal
                                                                  : -hit.geometric_normal;
      Ray shadow;
      shadow.origin = hit.point + n * (kRayOffsetPerScale * hit.scale);
      shadow.direction = centre - shadow.origin;
      shadow.tmax = 0.999f;
      const float d2 = Dot(shadow.direction, shadow.direction);
      const float cos_surface = Dot(n, shadow.direction),
                  cos_light = -Dot(light_normal, shadow.direction);
      if (cos_surface <= 0 || cos_light <= 0) continue;
      ++rays;
      if (scene.accelerator().Occluded(shadow)) continue;
      sum += power * cos_surface * cos_light / (d2 * d2);
    }
  *sink += sum;
  return rays;
}

void BM_MinimalLoop(benchmark::State& state) {
  const Scene& scene = CachedScene(static_cast<int>(state.range(0)));
  tbb::task_arena arena(static_cast<int>(state.range(1)));
  const int height = scene.camera().height();
  uint64_t rays = 0;
  for (auto _ : state) {
    std::atomic<uint64_t> shot{0};
    float sink = 0;
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<int>(0, height, 8), [&](const auto& r) {
        float local = 0;
        shot += MinimalDirectLighting(scene, r.begin(), r.end(), &local);
        benchmark::DoNotOptimize(local);
      });
    });
    benchmark::DoNotOptimize(sink);
    rays += shot;
  }
  state.counters["rays"] = benchmark::Counter(static_cast<double>(rays) / state.iterations());
  state.counters["rays_per_s"] =
      benchmark::Counter(static_cast<double>(rays), benchmark::Counter::kIsRate);
  state.SetLabel(kScenes[state.range(0)]);
}

// The rays of the minimal loop, traced with no shading (all single rays, as it shoots them).
void BM_MinimalLoopRaw(benchmark::State& state) {
  static std::map<int, std::unique_ptr<Accelerator::RayLog>> cache;
  auto& log = cache[static_cast<int>(state.range(0))];
  if (!log) {
    log = std::make_unique<Accelerator::RayLog>();
    const Scene& scene = CachedScene(static_cast<int>(state.range(0)));
    float sink = 0;
    Accelerator::SetThreadRayLog(log.get());
    MinimalDirectLighting(scene, 0, scene.camera().height(), &sink);
    Accelerator::SetThreadRayLog(nullptr);
  }
  ReplayRays(state, *log, true);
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
BENCHMARK(BM_RawEmbreeSingle)->Apply(SceneAndThreads);
BENCHMARK(BM_MinimalLoop)->Apply(SceneAndThreads);
BENCHMARK(BM_MinimalLoopRaw)->Apply(SceneAndThreads);
BENCHMARK_CAPTURE(BM_CameraRays, Single, false)->DenseRange(0, 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_CameraRays, Packet, true)->DenseRange(0, 1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace adaptrace

BENCHMARK_MAIN();
