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
// RendererShare/<scene>/<threads>: a render, its rays as the same calls and as single rays,
//   back to back each iteration: of_same_calls_pct and of_single_pct are the medians of the
//   iterations' replay / render time ratios (the renderer's rays/s as a share of raw
//   Embree's), steadier on a shared host than ratios of the separate benchmarks above.
// CameraRays{Single,Packet}/<scene>: camera rays alone, one at a time vs 8-wide packets.
// The ratio Renderer / RawEmbree is the share of Embree throughput the renderer keeps.

#include <adaptrace/render/integrator.h>
#include <adaptrace/render/renderer.h>
#include <adaptrace/scene/builtin_scenes.h>
#include <benchmark/benchmark.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <vector>

#include "ray_recorder.h"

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
    const bench::RayRecording recorder(slot.get());
    Render(CachedScene(index), options);
  }
  return *slot;
}

// Traces `log` once with no shading at all, split in 1000ths over the arena's threads.
void ReplayOnce(const Scene& scene, const Accelerator::RayLog& log, tbb::task_arena& arena,
                bool single_rays) {
  std::atomic<size_t> hits{0};
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, 1000, 10), [&](const auto& r) {
      hits += scene.accelerator().Replay(log, r.begin(), r.end(), single_rays);
    });
  });
  benchmark::DoNotOptimize(hits.load());
}

// Traces `log` again with no shading at all, on state.range(1) threads.
void ReplayRays(benchmark::State& state, const Accelerator::RayLog& log, bool single_rays) {
  const Scene& scene = CachedScene(static_cast<int>(state.range(0)));
  tbb::task_arena arena(static_cast<int>(state.range(1)));
  uint64_t rays = 0;
  for (auto _ : state) {
    ReplayOnce(scene, log, arena, single_rays);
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
    const bench::RayRecording recorder(log.get());
    MinimalDirectLighting(scene, 0, scene.camera().height(), &sink);
  }
  ReplayRays(state, *log, true);
}

// Render, the same calls and the single-ray replay back to back in every iteration; the
// shares are the medians of the iterations' ratios. Separate benchmarks run seconds apart,
// and this host's speed drifts by tens of percent over seconds: a ratio of runs made back to
// back is the steadier figure. The iteration time is the render's.
void BM_RendererShare(benchmark::State& state) {
  const int index = static_cast<int>(state.range(0));
  const Scene& scene = CachedScene(index);
  const Accelerator::RayLog& log = RecordedRays(index);
  RenderOptions options;
  options.threads = static_cast<int>(state.range(1));
  tbb::task_arena arena(options.threads);
  const auto replay = [&](bool single_rays) { ReplayOnce(scene, log, arena, single_rays); };
  using Clock = std::chrono::steady_clock;
  const auto seconds = [](Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
  };
  std::vector<double> same_shares, single_shares;
  uint64_t rays = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    const RenderResult result = Render(scene, options);
    const auto t1 = Clock::now();
    replay(false);
    const auto t2 = Clock::now();
    replay(true);
    const auto t3 = Clock::now();
    benchmark::DoNotOptimize(result.film.colour(0, 0));
    rays += result.rays().total();
    state.SetIterationTime(seconds(t0, t1));
    same_shares.push_back(seconds(t1, t2) / seconds(t0, t1));
    single_shares.push_back(seconds(t2, t3) / seconds(t0, t1));
  }
  const auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
  };
  state.counters["rays_per_s"] =
      benchmark::Counter(static_cast<double>(rays), benchmark::Counter::kIsRate);
  state.counters["of_same_calls_pct"] = 100 * median(same_shares);
  state.counters["of_single_pct"] = 100 * median(single_shares);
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
BENCHMARK(BM_RawEmbreeSingle)->Apply(SceneAndThreads);
BENCHMARK(BM_RendererShare)
    ->ArgsProduct({{0, 1}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime();
BENCHMARK(BM_MinimalLoop)->Apply(SceneAndThreads);
BENCHMARK(BM_MinimalLoopRaw)->Apply(SceneAndThreads);
BENCHMARK_CAPTURE(BM_CameraRays, Single, false)->DenseRange(0, 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_CameraRays, Packet, true)->DenseRange(0, 1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace adaptrace

BENCHMARK_MAIN();
