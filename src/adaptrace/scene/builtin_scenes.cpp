#include <adaptrace/scene/builtin_scenes.h>
#include <adaptrace/scene/hard_cases.h>
#include <adaptrace/scene/paper_figures.h>
#include <adaptrace/util/errors.h>

#include <functional>
#include <map>

namespace adaptrace {

namespace {

// The paper's kind of scene: a floor and a back wall, a mirror sphere, a shiny red sphere
// and a green card, lit by one square area light from above; every effect off. The first
// default scene, kept as the base of builtin:bigmesh (whose benchmarks it keeps).
SceneDescription ClassicScene() {
  SceneDescription scene;
  scene.name = "builtin:default";
  scene.camera.eye = {0, 2.2f, 7.5f};
  scene.camera.target = {0, 0.9f, 0};
  scene.camera.vertical_fov_degrees = 40;
  scene.image = {640, 480};
  scene.background = {0.02f, 0.02f, 0.03f};
  scene.ambient = {0.03f, 0.03f, 0.03f};
  scene.max_depth = 5;

  const int floor = scene.AddMaterial({.name = "floor", .diffuse = {0.7f, 0.7f, 0.65f}});
  const int wall = scene.AddMaterial({.name = "wall", .diffuse = {0.55f, 0.6f, 0.7f}});
  const int red = scene.AddMaterial({.name = "red",
                                     .diffuse = {0.75f, 0.15f, 0.12f},
                                     .specular = {0.3f, 0.3f, 0.3f},
                                     .shininess = 60});
  const int mirror = scene.AddMaterial(
      {.name = "mirror", .diffuse = {0.05f, 0.05f, 0.05f}, .reflective = {0.85f, 0.85f, 0.85f}});
  const int green = scene.AddMaterial({.name = "green", .diffuse = {0.2f, 0.6f, 0.25f}});

  scene.quads.push_back({{-6, 0, -4}, {0, 0, 10}, {12, 0, 0}, floor});  // floor faces +y
  scene.quads.push_back({{-6, 0, -4}, {12, 0, 0}, {0, 6, 0}, wall});    // back wall faces +z
  scene.spheres.push_back({{-1.6f, 1.0f, 0.0f}, 1.0f, mirror});
  scene.spheres.push_back({{1.3f, 0.7f, 0.9f}, 0.7f, red});
  // A small upright card (two-sided quad) that casts a long shadow.
  scene.quads.push_back({{0.0f, 0.0f, -1.6f}, {1.2f, 0, -0.4f}, {0, 1.6f, 0}, green});

  // Square light facing down (edge_u x edge_v points to -y).
  scene.quad_lights.push_back({{-0.75f, 4.5f, -0.25f}, {1.5f, 0, 0}, {0, 0, 1.5f}, {14, 14, 13}});
  return scene;
}

// What `adaptrace render` shows with no arguments: the classic scene with the mirror made
// glossy and the red sphere moving, rendered with the paper's adaptive methods: TUM
// antialiasing, TPM soft shadows, adaptive glossy reflection, and motion blur over jittered
// times (adaptive motion blur cannot be combined with TUM). Its heatmaps show where each
// method spent its rays: edges, penumbrae, the glossy sphere's highlights, the blur.
SceneDescription DefaultScene() {
  SceneDescription scene = ClassicScene();
  Material& metal = scene.materials[3];  // the mirror, blurred a little
  metal.reflective = {0.8f, 0.8f, 0.8f};
  metal.roughness = 0.15f;
  scene.spheres[1].velocity = {0.5f, 0, 0};  // the red sphere, over the shutter [0, 1]
  // About 2.5 s of CPU at 640 x 480 (docs/cli.md): 1.3 s on two cores.
  scene.render.aa = {Method::kTum, 64, 0.05f};
  scene.render.shadows = {Method::kTpm, 64, 0.01f};
  scene.render.glossy = {Method::kAdaptive, 32, 0.05f};
  scene.render.motion = {Method::kJittered, 8, 0.01f};
  return scene;
}

// A bumpy sphere of `rings` x 2 `rings` quads split into triangles, with smooth normals:
// a closed 1M-triangle mesh at rings = 500, for testing and measuring big scenes.
TriangleMesh BumpySphere(Vec3 centre, float radius, int rings, int material) {
  TriangleMesh mesh;
  mesh.source = "bumpy sphere";
  mesh.material = material;
  const int segments = 2 * rings;
  const auto index = [&](int ring, int segment) {
    return static_cast<uint32_t>(ring * (segments + 1) + segment);
  };
  mesh.positions.reserve(static_cast<size_t>(rings + 1) * (segments + 1));
  for (int ring = 0; ring <= rings; ++ring) {
    const float theta = kPi * ring / rings;
    for (int segment = 0; segment <= segments; ++segment) {
      const float phi = 2 * kPi * segment / segments;
      const Vec3 direction(std::sin(theta) * std::cos(phi), std::cos(theta),
                           std::sin(theta) * std::sin(phi));
      const float bump = 1 + 0.06f * std::sin(9 * theta) * std::sin(7 * phi);
      mesh.positions.push_back(centre + direction * (radius * bump));
    }
  }
  mesh.triangles.reserve(static_cast<size_t>(rings) * segments * 2);
  for (int ring = 0; ring < rings; ++ring)
    for (int segment = 0; segment < segments; ++segment) {
      const uint32_t a = index(ring, segment), b = index(ring, segment + 1);
      const uint32_t c = index(ring + 1, segment), d = index(ring + 1, segment + 1);
      mesh.triangles.push_back({a, b, c});
      mesh.triangles.push_back({b, d, c});
    }
  // Smooth normals: area-weighted sum of the faces around each vertex.
  mesh.normals.assign(mesh.positions.size(), Vec3(0.0f));
  for (const auto& t : mesh.triangles) {
    const Vec3 n = Cross(mesh.positions[t[1]] - mesh.positions[t[0]],
                         mesh.positions[t[2]] - mesh.positions[t[0]]);
    for (uint32_t v : t) mesh.normals[v] += n;
  }
  for (Vec3& n : mesh.normals) {
    const float length = Length(n);
    n = length > 0 ? n / length : Vec3(0, 1, 0);
  }
  return mesh;
}

// The classic default scene with its red sphere replaced by a million-triangle mesh.
SceneDescription BigMeshScene() {
  SceneDescription scene = ClassicScene();
  scene.name = "builtin:bigmesh";
  const Sphere replaced = scene.spheres.back();
  scene.spheres.pop_back();
  scene.meshes.push_back(BumpySphere(replaced.center, replaced.radius, 500, replaced.material));
  return scene;
}

// The classic scene lit by the newer kinds of light instead of its square: a triangle light
// above (soft shadows by the scene's method), a warm spot on the red sphere, a cool, dim
// directional light from the left (hard shadows) and a dim sky.
SceneDescription LightsScene() {
  SceneDescription scene = ClassicScene();
  scene.name = "builtin:lights";
  scene.quad_lights.clear();
  // Faces down: (v1 - v0) x (v2 - v0) points to -y.
  scene.triangle_lights.push_back(
      {{Vec3{-0.9f, 4.5f, -0.6f}, Vec3{0.9f, 4.5f, -0.6f}, Vec3{0.0f, 4.5f, 1.0f}}, {16, 15, 13}});
  scene.spot_lights.push_back(MakeSpotLight({3.0f, 3.5f, 3.0f},
                                            Vec3{1.3f, 0.7f, 0.9f} - Vec3{3.0f, 3.5f, 3.0f},
                                            {30, 24, 16}, 0.12f, 0.3f));
  scene.directional_lights.push_back(MakeDirectionalLight({1, -0.6f, -0.3f}, {0.25f, 0.3f, 0.4f}));
  // A dim blue sky all round (32 rays per point under TPM: see docs/scene-format.md).
  EnvironmentLight sky;
  sky.colour = {0.06f, 0.08f, 0.12f};
  scene.environment = sky;
  scene.render.shadows = {Method::kTpm, 32, 0.01f};
  return scene;
}

using Registry = std::map<std::string, std::pair<std::string, std::function<SceneDescription()>>>;

const Registry& Scenes() {
  static const Registry registry = [] {
    Registry r = {
        {"default",
         {"a glossy and a moving sphere and a card under an area light, adaptively sampled",
          DefaultScene}},
        {"bigmesh",
         {"spheres (one mirror) and a card, the red sphere a 1M-triangle mesh; effects off",
          BigMeshScene}},
        {"lights",
         {"the default scene's spheres and card under a triangle light, a spot and a "
          "directional light",
          LightsScene}},
    };
    for (const PaperFigure& figure : PaperFigures()) r[figure.name] = {figure.summary, figure.make};
    for (const HardCase& c : HardCases()) {
      r[c.name] = {c.summary, [make = c.make] { return make(true); }};
      r[c.name + "-featureless"] = {"the " + c.name + " scene without its feature",
                                    [make = c.make] { return make(false); }};
    }
    return r;
  }();
  return registry;
}

}  // namespace

std::vector<BuiltinSceneInfo> ListBuiltinScenes() {
  std::vector<BuiltinSceneInfo> list;
  for (const auto& [name, entry] : Scenes()) list.push_back({name, entry.first});
  return list;
}

SceneDescription MakeBuiltinScene(const std::string& name) {
  const auto it = Scenes().find(name);
  if (it == Scenes().end()) {
    std::string known;
    for (const auto& [known_name, entry] : Scenes())
      known += (known.empty() ? "" : ", ") + known_name;
    throw InputError("builtin:" + name + ": error: no such built-in scene (known: " + known + ")");
  }
  return it->second.second();
}

}  // namespace adaptrace
