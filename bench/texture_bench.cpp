// Texture lookups (issue 22, "Speed"): the cost of one filtered lookup, and what textures cost
// a render per shading point: the same scenes rendered with and without their textures.
//
//   build/adaptrace_texture_bench [--benchmark_filter=...]
//
// BM_Lookup*      one LookupTexture at random (u, v): a 1024 x 1024 image over footprints
//                 from below a texel (bilinear on level 0) to many (trilinear), the checker.
// BM_Render/...   a render at 160 x 120, one thread, hard shadows; counters: rays/s and
//                 ns per shading point (camera rays that hit a surface are the points here;
//                 every ray's hit is shaded). Scenes:
//                   quads         builtin:default-like quad-light scene, untextured
//                   quads_checker the same, every material with a filtered checker
//                   quads_image   the same, every material with a 1024^2 image texture
//                   gltf_plain    assimp's BoxTextured.glb under a quad light, textures off
//                   gltf_textured the same with its texture
// The target: the textured renders keep >= 80% of their untextured rays/s.

#include <adaptrace/render/renderer.h>
#include <adaptrace/render/scene.h>
#include <adaptrace/render/textures.h>
#include <adaptrace/scene/builtin_scenes.h>
#include <adaptrace/scene/gltf_scene.h>
#include <adaptrace/scene/texture_loading.h>
#include <adaptrace/util/random.h>
#include <benchmark/benchmark.h>

#include <filesystem>
#include <vector>

namespace adaptrace {
namespace {

Texture NoiseImage(int size) {
  std::vector<Rgb> texels;
  const RandomStream random(5);
  for (int i = 0; i < size * size; ++i) {
    const Vec2 u = random.Uniform2D(static_cast<uint64_t>(i));
    texels.push_back(Rgb(u.x, u.y, 0.5f));
  }
  return MakeImageTexture(size, size, std::move(texels), "noise");
}

void BM_LookupImage(benchmark::State& state) {
  const Texture texture = NoiseImage(1024);
  const float width = static_cast<float>(state.range(0)) / 1024.0f / 4;  // in quarter texels
  const RandomStream random(9);
  std::vector<Vec2> uv(4096);
  for (size_t i = 0; i < uv.size(); ++i) uv[i] = random.Uniform2D(i);
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(LookupTexture(texture, uv[i].x, uv[i].y, width));
    i = (i + 1) & 4095;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_LookupImage)->Arg(0)->Arg(2)->Arg(6)->Arg(64)->Arg(4096);

void BM_LookupChecker(benchmark::State& state) {
  const Texture texture = MakeCheckerTexture(16, Rgb(0.1f), Rgb(0.9f));
  const float width = static_cast<float>(state.range(0)) / 1000.0f;
  const RandomStream random(9);
  std::vector<Vec2> uv(4096);
  for (size_t i = 0; i < uv.size(); ++i) uv[i] = random.Uniform2D(i);
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(LookupTexture(texture, uv[i].x, uv[i].y, width));
    i = (i + 1) & 4095;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_LookupChecker)->Arg(0)->Arg(10)->Arg(1000);

enum SceneKind { kQuads, kQuadsChecker, kQuadsImage, kGltfPlain, kGltfTextured };

SceneDescription QuadScene(SceneKind kind) {
  SceneDescription scene = MakeBuiltinScene("default");
  scene.render = {};
  scene.image = {160, 120};
  if (kind == kQuadsChecker) scene.textures.push_back(MakeCheckerTexture(8, Rgb(0.2f), Rgb(1.0f)));
  if (kind == kQuadsImage) scene.textures.push_back(NoiseImage(1024));
  if (kind != kQuads)
    for (Material& m : scene.materials) m.textures.diffuse = 0;
  return scene;
}

const std::filesystem::path kBox =
    "/usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb";

SceneDescription GltfScene(SceneKind kind) {
  SceneDescription scene = LoadGltfScene(kBox);
  scene.image = {160, 120};
  scene.point_lights.clear();
  const Vec3 eye = scene.camera.eye;
  scene.quad_lights.push_back({eye + Vec3(-0.5f, 1.0f, -0.5f), {1, 0, 0}, {0, 0, 1}, Rgb(4.0f)});
  if (kind == kGltfPlain) {
    for (Material& m : scene.materials) m.textures = {};
    for (TriangleMesh& mesh : scene.meshes) mesh.uvs.clear();
  }
  return scene;
}

void BM_Render(benchmark::State& state) {
  const auto kind = static_cast<SceneKind>(state.range(0));
  if ((kind == kGltfPlain || kind == kGltfTextured) && !std::filesystem::exists(kBox)) {
    state.SkipWithError("assimp-testmodels is not installed");
    return;
  }
  const SceneDescription description = kind >= kGltfPlain ? GltfScene(kind) : QuadScene(kind);
  const Scene scene(description);
  RenderOptions options;
  options.settings = description.render;
  options.settings.shadows.method = Method::kUniform;
  options.settings.shadows.rays = 4;
  options.threads = 1;
  uint64_t rays = 0, points = 0;
  for (auto _ : state) {
    const RenderResult result = Render(scene, options);
    rays += result.rays().total();
    points += result.counts.effect(Effect::kShadows).points;
  }
  state.counters["rays/s"] =
      benchmark::Counter(static_cast<double>(rays), benchmark::Counter::kIsRate);
  state.counters["ns/point"] = benchmark::Counter(
      static_cast<double>(points), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Render)
    ->ArgName("scene")
    ->Arg(kQuads)
    ->Arg(kQuadsChecker)
    ->Arg(kQuadsImage)
    ->Arg(kGltfPlain)
    ->Arg(kGltfTextured)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(1.0);

}  // namespace
}  // namespace adaptrace

BENCHMARK_MAIN();
