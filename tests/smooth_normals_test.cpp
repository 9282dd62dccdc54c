// Smooth normals for meshes without them ("smooth": true, smooth_normals.h).

#include <adaptrace/scene/scene_file.h>
#include <adaptrace/scene/smooth_normals.h>
#include <adaptrace/util/errors.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "test_support.h"

namespace adaptrace {
namespace {

// A UV sphere of radius 1 with flat facets: every triangle has its own three vertices.
TriangleMesh FacetedSphere(int segments, int rings) {
  // The seam and the poles at exactly the same positions from every side.
  const auto point = [&](int ring, int segment) {
    if (ring == 0 || ring == rings) return Vec3(0, ring == 0 ? 1 : -1, 0);
    const double theta = std::numbers::pi * ring / rings;
    const double phi = 2 * std::numbers::pi * (segment % segments) / segments;
    return Vec3(static_cast<float>(std::sin(theta) * std::cos(phi)),
                static_cast<float>(std::cos(theta)),
                static_cast<float>(std::sin(theta) * std::sin(phi)));
  };
  TriangleMesh mesh;
  const auto add = [&](const Vec3& a, const Vec3& b, const Vec3& c) {
    const auto first = static_cast<uint32_t>(mesh.positions.size());
    mesh.positions.insert(mesh.positions.end(), {a, b, c});
    mesh.triangles.push_back({first, first + 1, first + 2});
  };
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      const Vec3 a = point(r, s), b = point(r, s + 1), c = point(r + 1, s + 1), d = point(r + 1, s);
      // Outward winding; the pole rows have one triangle per segment.
      if (r > 0) add(a, b, d);
      if (r < rings - 1) add(b, c, d);
    }
  }
  return mesh;
}

// The unit cube's 8 corners and 12 triangles, wound outwards.
TriangleMesh Cube() {
  TriangleMesh mesh;
  for (int i = 0; i < 8; ++i) mesh.positions.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  const uint32_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    mesh.triangles.push_back({q[0], q[1], q[2]});
    mesh.triangles.push_back({q[0], q[2], q[3]});
  }
  return mesh;
}

Vec3 FaceNormal(const TriangleMesh& mesh, const std::array<uint32_t, 3>& t) {
  return Normalize(Cross(mesh.positions[t[1]] - mesh.positions[t[0]],
                         mesh.positions[t[2]] - mesh.positions[t[0]]));
}

// In double, and through atan2: acos of a float dot product is 0.02 degrees off near 0.
double AngleDegrees(const Vec3& a, const Vec3& b) {
  const double ax = a.x, ay = a.y, az = a.z, bx = b.x, by = b.y, bz = b.z;
  const double cx = ay * bz - az * by, cy = az * bx - ax * bz, cz = ax * by - ay * bx;
  return std::atan2(std::sqrt(cx * cx + cy * cy + cz * cz), ax * bx + ay * by + az * bz) * 180 /
         std::numbers::pi;
}

TEST(SmoothNormals, AFacetedSphereGetsNearlyItsAnalyticNormals) {
  TriangleMesh mesh = FacetedSphere(32, 16);
  const size_t triangles = mesh.triangles.size();
  ComputeSmoothNormals(mesh, 60);
  ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
  ASSERT_EQ(mesh.triangles.size(), triangles);
  // One vertex per sphere point: 30 per inner ring, 15 rings, plus the two poles.
  EXPECT_EQ(mesh.positions.size(), 32u * 15u + 2u);
  double worst = 0, flat_worst = 0;
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    EXPECT_NEAR(Length(mesh.normals[v]), 1.0f, 1e-6f);
    worst = std::max(worst, AngleDegrees(mesh.normals[v], Normalize(mesh.positions[v])));
  }
  for (const auto& t : mesh.triangles) {
    for (uint32_t v : t) {
      flat_worst =
          std::max(flat_worst, AngleDegrees(FaceNormal(mesh, t), Normalize(mesh.positions[v])));
    }
  }
  // The facets are up to 11.25 degrees (one segment) off the analytic normal at a corner.
  EXPECT_GT(flat_worst, 5.0);
  EXPECT_LT(worst, 0.5) << "flat facets were " << flat_worst << " degrees off";
}

TEST(SmoothNormals, ACubeWithACreaseOf60KeepsFlatFaces) {
  for (const float crease : {60.0f, 0.0f, 89.0f}) {
    TriangleMesh mesh = Cube();
    ComputeSmoothNormals(mesh, crease);
    // Each corner split three ways, one vertex per face it is on.
    EXPECT_EQ(mesh.positions.size(), 24u) << crease;
    for (const auto& t : mesh.triangles) {
      const Vec3 face = FaceNormal(mesh, t);
      for (uint32_t v : t) EXPECT_EQ(mesh.normals[v], face) << crease;
    }
  }
}

TEST(SmoothNormals, ACubeWithACreaseBeyond90IsSmoothedAtItsCorners) {
  TriangleMesh mesh = Cube();
  ComputeSmoothNormals(mesh, 100);
  ASSERT_EQ(mesh.positions.size(), 8u);
  // Each face meets a corner with 90 degrees of angle, so the corner normal is the diagonal.
  for (size_t v = 0; v < 8; ++v) {
    const Vec3 diagonal = Normalize(mesh.positions[v] - Vec3(0.5f));
    EXPECT_LT(AngleDegrees(mesh.normals[v], diagonal), 1e-3) << v;
  }
}

TEST(SmoothNormals, ATriangleOfNoAreaGetsAUnitNormalAndJoinsNothing) {
  TriangleMesh mesh = Cube();
  mesh.positions.emplace_back(2, 0, 0);
  mesh.triangles.push_back({0, 1, 8});  // on a line: no area
  ComputeSmoothNormals(mesh, 60);
  EXPECT_EQ(mesh.positions.size(), 24u + 3u);
  for (uint32_t v : mesh.triangles.back()) EXPECT_EQ(mesh.normals[v], Vec3(0, 0, 1));
  for (const Vec3& n : mesh.normals) EXPECT_NEAR(Length(n), 1.0f, 1e-6f);
}

// ---- Through the scene file -------------------------------------------------------------

std::string SceneError(const std::string& text) {
  try {
    ParseSceneText(text, "scene.json", ".");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError for " << text;
  return "";
}

// An inline mesh: a tent of two triangles meeting at 90 degrees along the x axis.
constexpr const char* kTent =
    R"({"type": "mesh", "positions": [[0, 0, 0], [1, 0, 0], [0, 1, 1], [0, 1, -1]],
         "triangles": [[0, 2, 1], [0, 1, 3]])";

TEST(SmoothNormalsScene, SmoothAndCreaseAngleAreRead) {
  const SceneDescription flat =
      ParseSceneText(std::string(R"({"objects": [)") + kTent + "}]}", "scene.json", ".");
  EXPECT_TRUE(flat.meshes.at(0).normals.empty());
  EXPECT_FALSE(flat.meshes.at(0).smooth);

  const SceneDescription split = ParseSceneText(
      std::string(R"({"objects": [)") + kTent + R"(, "smooth": true}]})", "scene.json", ".");
  const TriangleMesh& creased = split.meshes.at(0);
  EXPECT_TRUE(creased.smooth);
  EXPECT_EQ(creased.crease_angle_degrees, 60.0f);
  EXPECT_EQ(creased.positions.size(), 6u);  // 90 degrees > 60: the ridge is split
  ASSERT_EQ(creased.normals.size(), 6u);

  const SceneDescription joined = ParseSceneText(
      std::string(R"({"objects": [)") + kTent + R"(, "smooth": true, "crease_angle": 120}]})",
      "scene.json", ".");
  const TriangleMesh& smooth = joined.meshes.at(0);
  EXPECT_EQ(smooth.crease_angle_degrees, 120.0f);
  ASSERT_EQ(smooth.positions.size(), 4u);
  // Along the ridge the two sides average to straight up (the faces' normals are
  // (0, 1, -1) / sqrt 2 and (0, 1, 1) / sqrt 2).
  for (size_t v = 0; v < 4; ++v) {
    if (smooth.positions[v].y != 0) continue;
    EXPECT_LT(AngleDegrees(smooth.normals[v], Vec3(0, 1, 0)), 1e-4);
  }
}

TEST(SmoothNormalsScene, BadValuesAreLocatedErrors) {
  const std::string tent = std::string(R"({"objects": [)") + kTent;
  EXPECT_EQ(SceneError(tent + R"(, "smooth": "yes"}]})"),
            "scene.json:2:57: error: \"smooth\" must be true or false, got string");
  EXPECT_EQ(SceneError(tent + R"(, "smooth": true, "crease_angle": 190}]})"),
            "scene.json:2:79: error: \"crease_angle\" must be between 0 and 180 degrees, got 190");
  EXPECT_EQ(SceneError(tent + R"(, "smooth": true, "crease_angle": -1}]})"),
            "scene.json:2:79: error: \"crease_angle\" must be between 0 and 180 degrees, got -1");
  EXPECT_EQ(SceneError(tent + R"(, "crease_angle": 30}]})"),
            "scene.json:2:63: error: \"crease_angle\" applies only with \"smooth\": true");
  EXPECT_EQ(SceneError(tent + R"(, "normals": [[0, 1, 0], [0, 1, 0], [0, 1, 0], [0, 1, 0]],
                                   "smooth": true}]})"),
            "scene.json:2:47: error: mesh \"normals\" cannot be combined with \"smooth\"");
}

TEST(SmoothNormalsScene, AMeshFileIsSmoothedToo) {
  const std::filesystem::path folder = testing::FreshFolder("smooth_normals_file");
  // The unit cube of 8 vertices and 6 quads.
  std::ofstream(folder / "cube.obj") << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                                        "v 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
                                        "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\n"
                                        "f 4 8 7 3\nf 1 5 8 4\nf 2 3 7 6\n";
  const SceneDescription scene =
      ParseSceneText(R"({"objects": [{"type": "mesh", "file": "cube.obj", "smooth": true}]})",
                     "scene.json", folder);
  const TriangleMesh& mesh = scene.meshes.at(0);
  EXPECT_EQ(mesh.positions.size(), 24u);
  ASSERT_EQ(mesh.normals.size(), 24u);
  for (const auto& t : mesh.triangles) {
    for (uint32_t v : t) EXPECT_EQ(mesh.normals[v], FaceNormal(mesh, t));
  }
}

}  // namespace
}  // namespace adaptrace
