// Throughput of the whole renderer against raw Embree for the same rays.
//
//   build/adaptrace_bench --benchmark_counters_tabular=true
//
// Renderer/<scene>/<threads>: Render() end to end (camera packets, shading, shadow and
//   reflection rays), rays/s counted from the film.
// RawEmbree/<scene>/<threads>: the same camera, shadow and mirror rays traced with no shading
//   at all (a minimal direct-lighting loop over Embree), rays/s.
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
  state.counters["rays_per_s"] = benchmark::Counter(static_cast<double>(rays), benchmark::Counter::kIsRate);
  state.SetLabel(kScenes[state.range(0)]);
}

// Follows the rays the integrator would shoot (camera packet, one shadow ray per point
// light and per quad light centre, mirror bounces) but computes no colour.
uint64_t TraceRawRow(const Scene& scene, int y) {
  const SceneDescription& d = scene.description();
  const Accelerator& accelerator = scene.accelerator();
  constexpr int kPacket = Accelerator::kPacketSize;
  Ray rays[kPacket];
  SurfaceHit hits[kPacket];
  bool found[kPacket];
  uint64_t count = 0;
  const auto shade = [&](auto&& self, const Ray& ray, const SurfaceHit& hit, int depth) -> void {
    if (hit.light >= 0) return;
    const Vec3 face = Dot(hit.geometric_normal, ray.direction) <= 0 ? hit.geometric_normal
                                                                     : -hit.geometric_normal;
    const Vec3 origin = OffsetRayOrigin(hit.point, face, face);
    const auto shadow = [&](const Vec3& target) {
      Ray s;
      s.origin = origin;
      s.direction = target - origin;
      s.tmax = 1.0f - 1e-4f;
      ++count;
      benchmark::DoNotOptimize(accelerator.Occluded(s));
    };
    for (const PointLight& l : d.point_lights)
      if (Dot(l.position - hit.point, face) > 0) shadow(l.position);
    for (const QuadLight& l : d.quad_lights)
      if (Dot(l.Centre() - hit.point, face) > 0 && Dot(hit.point - l.corner, l.Normal()) > 0)
        shadow(l.Centre());
    if (MaxComponent(d.materials[hit.material].reflective) > 0 && depth < d.max_depth) {
      Ray r;
      r.direction = Normalize(Reflect(ray.direction, face));
      r.origin = OffsetRayOrigin(hit.point, face, r.direction);
      ++count;
      SurfaceHit next;
      if (accelerator.Intersect(r, &next)) self(self, r, next, depth + 1);
    }
  };
  const int width = scene.camera().width();
  for (int x0 = 0; x0 < width; x0 += kPacket) {
    const int n = std::min(kPacket, width - x0);
    for (int i = 0; i < n; ++i)
      rays[i] = scene.camera().GenerateRay({{x0 + i + 0.5f, y + 0.5f}});
    accelerator.IntersectPacket(rays, n, hits, found);
    count += n;
    for (int i = 0; i < n; ++i)
      if (found[i]) shade(shade, rays[i], hits[i], 0);
  }
  return count;
}

void BM_RawEmbree(benchmark::State& state) {
  const Scene& scene = CachedScene(static_cast<int>(state.range(0)));
  tbb::task_arena arena(static_cast<int>(state.range(1)));
  uint64_t rays = 0;
  for (auto _ : state) {
    std::atomic<uint64_t> traced{0};
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<int>(0, scene.camera().height(), 16), [&](const auto& r) {
        uint64_t local = 0;
        for (int y = r.begin(); y != r.end(); ++y) local += TraceRawRow(scene, y);
        traced += local;
      });
    });
    rays += traced;
  }
  state.counters["rays"] = benchmark::Counter(static_cast<double>(rays) / state.iterations());
  state.counters["rays_per_s"] = benchmark::Counter(static_cast<double>(rays), benchmark::Counter::kIsRate);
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
  state.counters["rays_per_s"] = benchmark::Counter(static_cast<double>(rays), benchmark::Counter::kIsRate);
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
