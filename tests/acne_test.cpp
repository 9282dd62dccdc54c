// Self-intersection ("acne") through the real renderer, with known answers:
// - a diffuse sphere (or mesh, or quad) alone under a point light: nothing can shadow a
//   convex object lit from outside, so every pixel is the unshadowed Lambert value at the
//   point the camera ray hit; a speckled self-shadow shows as pixels darker than that;
// - a mirror sphere alone under a uniform background: a convex mirror only sees the sky, so
//   the whole image is the background; a reflected ray that hits its own surface is darker;
// - the same scenes far from the origin (coordinates ~1e5), and a scene with contact
//   shadows translated by 1e5 gives the same image as at the origin.
// Curved (small, unit and huge spheres, triangle-mesh spheres), grazing light and view
// near the terminator and the silhouette, and back faces (seen from inside, from behind).

#include <adaptrace/render/renderer.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>

#include "test_support.h"

namespace adaptrace {
namespace {

constexpr Rgb kBackground{0.25f, 0.5f, 0.75f};

// A UV sphere of `rings` x 2 `rings` quads split into triangles, outward winding; with
// `smooth`, unit normals at the vertices (interpolated shading normals).
TriangleMesh MeshSphere(const Vec3& centre, float radius, int rings, bool smooth, int material) {
  TriangleMesh mesh;
  mesh.source = "mesh sphere";
  mesh.material = material;
  const int segments = 2 * rings;
  for (int i = 0; i <= rings; ++i) {
    const double theta = kPi * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double phi = 2 * kPi * j / segments;
      const Vec3 n(static_cast<float>(std::sin(theta) * std::cos(phi)),
                   static_cast<float>(std::cos(theta)),
                   static_cast<float>(std::sin(theta) * std::sin(phi)));
      mesh.positions.push_back(centre + n * radius);
      if (smooth) mesh.normals.push_back(n);
    }
  }
  const auto index = [&](int i, int j) {
    return static_cast<uint32_t>(i * segments + j % segments);
  };
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      // Outward: (a, c, b) and (b, c, d) seen from outside are counter-clockwise.
      const uint32_t a = index(i, j), b = index(i, j + 1), c = index(i + 1, j),
                     d = index(i + 1, j + 1);
      if (i > 0) mesh.triangles.push_back({a, b, c});
      if (i < rings - 1) mesh.triangles.push_back({b, d, c});
    }
  return mesh;
}

enum class Shape { kSphere, kFlatMesh, kSmoothMesh, kQuad };

struct AcneCase {
  std::string name;
  Shape shape;
  Vec3 centre;
  float radius;  // sphere or mesh radius; quad half-size
  Vec3 eye;      // camera, looking at `target`
  Vec3 target;
  Vec3 light;
  float fov = 40;
};

using testing::CaseName;
void PrintTo(const AcneCase& c, std::ostream* os) { *os << c.name; }

SceneDescription CaseScene(const AcneCase& c, const Material& material) {
  SceneDescription scene = testing::EmptyScene(96, 96);
  scene.materials = {material};
  scene.camera.eye = c.eye;
  scene.camera.target = c.target;
  scene.camera.vertical_fov_degrees = c.fov;
  switch (c.shape) {
    case Shape::kSphere:
      scene.spheres.push_back({c.centre, c.radius, 0});
      break;
    case Shape::kFlatMesh:
    case Shape::kSmoothMesh:
      scene.meshes.push_back(MeshSphere(c.centre, c.radius, 48, c.shape == Shape::kSmoothMesh, 0));
      break;
    case Shape::kQuad:  // in the plane y = centre.y, normal +y
      scene.quads.push_back({c.centre + Vec3(-c.radius, 0, c.radius), Vec3(2 * c.radius, 0, 0),
                             Vec3(0, 0, -2 * c.radius), 0});
      break;
  }
  return scene;
}

Vec3 Translated(const Vec3& p, const Vec3& by) { return p + by; }

AcneCase Moved(AcneCase c, const std::string& name, const Vec3& by) {
  c.name = name;
  c.centre = Translated(c.centre, by);
  c.eye = Translated(c.eye, by);
  c.target = Translated(c.target, by);
  c.light = Translated(c.light, by);
  return c;
}

// Light from the side, so the terminator (grazing light) and the silhouette (grazing view)
// are both in the picture.
std::vector<AcneCase> LitCases() {
  const Vec3 far(1e5f, -1e5f, 1e5f);
  const AcneCase unit{"UnitSphere", Shape::kSphere, {0, 0, 0}, 1, {0, 0, 4}, {0, 0, 0}, {5, 2, 1}};
  const AcneCase flat{"FlatMeshSphere", Shape::kFlatMesh, {0, 0, 0}, 1,
                      {0, 0, 4},        {0, 0, 0},        {5, 2, 1}};
  const AcneCase smooth{"SmoothMeshSphere", Shape::kSmoothMesh, {0, 0, 0}, 1,
                        {0, 0, 4},          {0, 0, 0},          {5, 2, 1}};
  std::vector<AcneCase> cases = {
      unit,
      {"SmallSphere",
       Shape::kSphere,
       {0, 0, 0},
       1e-3f,
       {0, 0, 4e-3f},
       {0, 0, 0},
       {5e-3f, 2e-3f, 1e-3f}},
      // A planet-sized sphere seen from just above it: a curved ground under a low light.
      {"HugeSphereFromAbove",
       Shape::kSphere,
       {0, -1e4f, 0},
       1e4f,
       {0, 2, 6},
       {0, 0, -4},
       {-20, 0.5f, -20},
       60},
      // A unit sphere seen from 1e4 away with a narrow field of view: long camera rays.
      {"UnitSphereFromFarAway",
       Shape::kSphere,
       {0, 0, 0},
       1,
       {0, 0, 1e4f},
       {0, 0, 0},
       {5, 2, 1},
       0.016f},
      flat,
      smooth,
      // Back faces: the inside of a sphere, camera and light inside.
      {"InsideSphere", Shape::kSphere, {0, 0, 0}, 5, {0, 0, 0}, {0, 0, -1}, {1, 2, 0}, 100},
      {"InsideFlatMeshSphere",
       Shape::kFlatMesh,
       {0, 0, 0},
       5,
       {0, 0, 0},
       {0, 0, -1},
       {1, 2, 0},
       100},
      // A floor under a light almost in its plane (grazing), and the same floor from below.
      {"QuadGrazingLight",
       Shape::kQuad,
       {0, 0, 0},
       50,
       {0, 1, 4},
       {0, 0, -4},
       {-40, 0.05f, -10},
       60},
      {"QuadFromBehind",
       Shape::kQuad,
       {0, 0, 0},
       50,
       {0, -1, 4},
       {0, 0, -4},
       {-40, -0.05f, -10},
       60},
      Moved(unit, "UnitSphereFarFromOrigin", far),
      Moved(flat, "FlatMeshSphereFarFromOrigin", far),
      Moved(smooth, "SmoothMeshSphereFarFromOrigin", far),
  };
  return cases;
}

class LambertWithoutAcne : public ::testing::TestWithParam<AcneCase> {};

TEST_P(LambertWithoutAcne, NoPixelIsDarkerThanTheUnshadowedLambertValue) {
  const AcneCase& c = GetParam();
  const Rgb intensity(1.0f);
  SceneDescription description = CaseScene(c, Material{.name = "white", .diffuse = Rgb(0.5f)});
  // Intensity scaled so the brightest point is about 1 whatever the scene's size.
  const float distance = Length(c.light - c.target);
  description.point_lights.push_back({c.light, intensity * (distance * distance)});
  const Scene scene(description);
  const RenderResult result = Render(scene, RenderOptions{});

  int lit = 0, grazing = 0, darker = 0;
  std::string first;
  for (int y = 0; y < scene.camera().height(); ++y)
    for (int x = 0; x < scene.camera().width(); ++x) {
      // The renderer's own camera ray and hit, so only shadowing can differ.
      const Ray ray = scene.camera().GenerateRay({{x + 0.5f, y + 0.5f}});
      SurfaceHit hit;
      if (!scene.accelerator().Intersect(ray, &hit)) continue;
      const Vec3 wo = Normalize(-ray.direction);
      const Vec3 face =
          Dot(hit.geometric_normal, wo) >= 0 ? hit.geometric_normal : -hit.geometric_normal;
      Vec3 n = hit.shading_normal;
      if (Dot(n, face) < 0) n = -n;
      const Vec3 to_light = c.light - hit.point;
      const double r2 = Dot(to_light, to_light);
      const Vec3 wi = Normalize(to_light);
      const double cosine = Dot(n, wi);
      // Light below the facet but above the interpolated normal: the facet itself hides
      // it (the shadow terminator of smooth shading), not acne.
      if (cosine <= 0 || Dot(face, wi) <= 0) continue;
      ++lit;
      grazing += cosine < 0.05;
      const double expected = 0.5 / kPi * description.point_lights[0].intensity.x * cosine / r2;
      const double got = result.film.colour(x, y).x;
      if (got < expected * (1 - 2e-3) - 1e-6) {
        if (darker++ == 0)
          first =
              fmt::format("pixel {},{}: {} instead of {} (cos {})", x, y, got, expected, cosine);
      }
    }
  EXPECT_GT(lit, 500);
  // Seen from outside or along the floor, the light grazes part of the picture.
  if (c.name.find("Inside") == std::string::npos && c.name != "QuadFromBehind") {
    EXPECT_GT(grazing, 0);
  }
  EXPECT_EQ(darker, 0) << "of " << lit << " lit pixels; first " << first;
}

INSTANTIATE_TEST_SUITE_P(Shapes, LambertWithoutAcne, ::testing::ValuesIn(LitCases()), CaseName);

class MirrorWithoutAcne : public ::testing::TestWithParam<AcneCase> {};

// Rendered with `glossy` rays when the mirror is rough.
void ExpectWholeImageIsBackground(const AcneCase& c, float roughness) {
  Material mirror{.name = "mirror", .diffuse = Rgb(0.0f), .reflective = Rgb(1.0f)};
  mirror.roughness = roughness;
  SceneDescription description = CaseScene(c, mirror);
  description.background = kBackground;
  description.max_depth = 8;
  RenderOptions options;
  if (roughness > 0) options.settings.glossy = {Method::kUniform, 8, 0.05f};
  const Scene scene(description);
  const RenderResult result = Render(scene, options);
  int wrong = 0;
  std::string first;
  for (int y = 0; y < scene.camera().height(); ++y)
    for (int x = 0; x < scene.camera().width(); ++x) {
      const Rgb got = result.film.colour(x, y);
      if (MaxAbsComponent(got - kBackground) > 1e-5f && wrong++ == 0)
        first = fmt::format("pixel {},{}: ({}, {}, {})", x, y, got.x, got.y, got.z);
    }
  EXPECT_GT(result.rays().reflection, 1000u);
  EXPECT_EQ(wrong, 0) << "pixels that are not the background; first " << first;
}

TEST_P(MirrorWithoutAcne, ConvexMirrorShowsOnlyTheBackground) {
  ExpectWholeImageIsBackground(GetParam(), 0);
}

TEST_P(MirrorWithoutAcne, RoughConvexMirrorShowsOnlyTheBackground) {
  ExpectWholeImageIsBackground(GetParam(), 0.3f);
}

std::vector<AcneCase> MirrorCases() {
  std::vector<AcneCase> cases;
  for (const AcneCase& c : LitCases())
    if (c.name.find("Inside") == std::string::npos && c.name.find("Behind") == std::string::npos)
      cases.push_back(c);
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Shapes, MirrorWithoutAcne, ::testing::ValuesIn(MirrorCases()), CaseName);

// A diffuse sphere resting just above a floor, a small sphere hovering close over it, a
// point light and a quad light: contact shadows and a penumbra that a too-large offset
// would lose and a too-small one would speckle.
SceneDescription ContactScene(const Vec3& at) {
  SceneDescription scene = testing::EmptyScene(96, 72);
  scene.materials = {Material{.name = "white", .diffuse = Rgb(0.7f)},
                     Material{.name = "mirror", .diffuse = Rgb(0.1f), .reflective = Rgb(0.8f)}};
  scene.camera.eye = at + Vec3(0, 2, 5);
  scene.camera.target = at + Vec3(0, 0.5f, 0);
  scene.camera.vertical_fov_degrees = 45;
  scene.background = Rgb(0.1f);
  scene.quads.push_back({at + Vec3(-4, 0, 4), Vec3(8, 0, 0), Vec3(0, 0, -8), 0});
  scene.spheres.push_back({at + Vec3(-0.6f, 0.52f, 0), 0.5f, 0});
  scene.spheres.push_back({at + Vec3(0.7f, 0.45f, 0.3f), 0.4f, 1});
  scene.spheres.push_back({at + Vec3(-0.6f, 1.3f, 0.2f), 0.1f, 0});  // 0.14 above the first
  scene.point_lights.push_back({at + Vec3(2, 4, 3), Rgb(12.0f)});
  scene.quad_lights.push_back(
      {at + Vec3(-1, 3, -1), Vec3(0, 0, 2), Vec3(2, 0, 0), Rgb(2.0f)});  // facing down
  scene.render.shadows = {Method::kUniform, 16, 0.01f};
  return scene;
}

TEST(FarFromOrigin, SceneTranslatedBy1e5GivesTheSameImage) {
  const Scene near(ContactScene({0, 0, 0}));
  const Scene far(ContactScene({1e5f, 1e5f, -1e5f}));
  RenderOptions options;
  options.settings = near.description().render;
  const RenderResult a = Render(near, options);
  const RenderResult b = Render(far, options);
  // Float spacing at 1e5 is 1/128: edges may move by a fraction of a pixel (1/30 unit), so
  // a few silhouette pixels may differ; shading, shadows and reflections must not.
  int different = 0;
  double sum_a = 0, sum_b = 0;
  for (int y = 0; y < a.film.height(); ++y)
    for (int x = 0; x < a.film.width(); ++x) {
      const float la = Luminance(a.film.colour(x, y)), lb = Luminance(b.film.colour(x, y));
      sum_a += la;
      sum_b += lb;
      different += std::abs(la - lb) > 0.02f + 0.02f * la;
    }
  EXPECT_LE(different, a.film.width() * a.film.height() / 100)
      << "pixels that differ by more than 2%";
  EXPECT_NEAR(sum_b / sum_a, 1.0, 0.005);
}

}  // namespace
}  // namespace adaptrace
