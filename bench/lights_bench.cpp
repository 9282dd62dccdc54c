// Cost per shading point of each kind of area light (issue 22, "Speed"): DirectLighting::
// Estimate at fixed points of the classic scene's floor and walls, the scene's square light
// replaced by the same emitter as other kinds of light.
//
//   build/adaptrace_lights_bench --benchmark_counters_tabular=true
//
// Lights/<light>/<method>: CPU time per shading point (per_point) and per shadow ray
// (per_ray), and shadow rays per point, <light> one of
//   quad       the classic scene's 1.5 x 1.5 square light (the yardstick)
//   triangles  the same square as two triangle lights
//   triangle   one triangle light, half of the square
//   mesh64     the square as an emissive mesh of 64 triangles (more than 8: one picked per
//              point by power)
//   sky        a constant environment instead (no area light)
//   map        an equirectangular map with a sun instead
// and <method> hard, uniform (16 rays), tpm (16, eps 0.01), sqm (depth 2).

#include <adaptrace/render/direct_lighting.h>
#include <adaptrace/render/scene.h>
#include <adaptrace/scene/builtin_scenes.h>
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <vector>

namespace adaptrace {
namespace {

const char* const kLights[] = {"quad", "triangles", "triangle", "mesh64", "sky", "map"};
const char* const kMethods[] = {"hard", "uniform", "tpm", "sqm"};

SceneDescription SceneWith(int light) {
  SceneDescription d = MakeBuiltinScene("default");
  d.render = {};
  const QuadLight square = d.quad_lights.front();
  if (light == 0) return d;
  d.quad_lights.clear();
  const Vec3 c0 = square.corner, u = square.edge_u, v = square.edge_v;
  switch (light) {
    case 1:
      d.triangle_lights.push_back({{c0, c0 + u, c0 + u + v}, square.radiance});
      d.triangle_lights.push_back({{c0, c0 + u + v, c0 + v}, square.radiance});
      break;
    case 2:
      d.triangle_lights.push_back({{c0, c0 + u, c0 + u + v}, square.radiance});
      break;
    case 3:  // 8 x 4 cells of two triangles each, tiling the square
      for (int i = 0; i < 8; ++i)
        for (int j = 0; j < 4; ++j) {
          const float s0 = i / 8.0f, s1 = (i + 1) / 8.0f, t0 = j / 4.0f, t1 = (j + 1) / 4.0f;
          const Vec3 a = c0 + u * s0 + v * t0, b = c0 + u * s1 + v * t0;
          const Vec3 c = c0 + u * s1 + v * t1, e = c0 + u * s0 + v * t1;
          d.triangle_lights.push_back({{a, b, c}, square.radiance});
          d.triangle_lights.push_back({{a, c, e}, square.radiance});
        }
      break;
    case 4: {
      EnvironmentLight sky;
      sky.colour = Rgb(0.8f, 0.9f, 1.0f);
      d.environment = sky;
      break;
    }
    default: {
      EnvironmentLight map;
      map.map = "bench";
      map.map_width = 256, map.map_height = 128;
      map.map_pixels.assign(256 * 128, Rgb(0.3f, 0.4f, 0.6f));
      for (int y = 20; y < 24; ++y)
        for (int x = 150; x < 154; ++x) map.map_pixels[y * 256 + x] = Rgb(2000.0f);
      d.environment = map;
    }
  }
  return d;
}

const Scene& CachedScene(int light) {
  static std::map<int, std::unique_ptr<Scene>> cache;
  auto& slot = cache[light];
  if (!slot) slot = std::make_unique<Scene>(SceneWith(light));
  return *slot;
}

// Points on the floor (y = 0) and the back wall (z = -4), facing the room.
std::vector<ShadingPoint> Points(const Scene& scene) {
  std::vector<ShadingPoint> points;
  const RandomStream random(99);
  for (int k = 0; k < 1024; ++k) {
    const Vec2 u = random.Uniform2D(k);
    const bool wall = k % 4 == 3;
    const Vec3 p = wall ? Vec3{-4 + 8 * u.x, 4 * u.y, -4} : Vec3{-4 + 8 * u.x, 0, -3.5f + 6 * u.y};
    const Vec3 n = wall ? Vec3{0, 0, 1} : Vec3{0, 1, 0};
    points.push_back({p, n, p + n * 1e-4f, Normalize(Vec3{0, 2.2f, 7.5f} - p),
                      &scene.material(wall ? 1 : 0), 0.0f});
  }
  return points;
}

void BM_Lights(benchmark::State& state) {
  const int light = static_cast<int>(state.range(0)), method = static_cast<int>(state.range(1));
  const Scene& scene = CachedScene(light);
  EffectSettings shadows;
  shadows.method =
      (const Method[]){Method::kBaseline, Method::kUniform, Method::kTpm, Method::kSqm}[method];
  shadows.rays = 16;
  shadows.eps = 0.01f;
  shadows.sqm_depth = 2;
  const DirectLighting lighting(scene, shadows, LightSampling::kSolidAngle);
  const std::vector<ShadingPoint> points = Points(scene);
  uint64_t shaded = 0, rays = 0;
  Rgb sink(0.0f);
  for (auto _ : state) {
    for (size_t i = 0; i < points.size(); ++i) {
      PixelCounts counts;
      sink += lighting.Estimate(points[i], RandomStream(i + 1), counts);
      rays += counts.rays.shadow;
    }
    shaded += points.size();
  }
  benchmark::DoNotOptimize(sink);
  // CPU seconds per point and per ray (printed with SI prefixes: 280n = 280 ns).
  state.counters["per_point"] = benchmark::Counter(
      static_cast<double>(shaded), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["rays_per_point"] = static_cast<double>(rays) / static_cast<double>(shaded);
  state.counters["per_ray"] = benchmark::Counter(
      static_cast<double>(rays), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetLabel(std::string(kLights[light]) + "/" + kMethods[method]);
}

BENCHMARK(BM_Lights)
    ->ArgsProduct({{0, 1, 2, 3, 4, 5}, {0, 1, 2, 3}})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(0.2);

}  // namespace
}  // namespace adaptrace

BENCHMARK_MAIN();
