// Geometry that a transform, a velocity or the renderer's own arithmetic takes beyond float
// range, although every number in the file is finite, is refused at the value responsible.

#include <adaptrace/scene/scene_file.h>
#include <adaptrace/util/errors.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <string_view>

#include "test_support.h"

namespace adaptrace {
namespace {

using testing::kTestFileName;
using testing::MarkedText;
using testing::RemoveMarker;
using testing::SceneError;

// `marked` is a scene with '@' right before the value the error must point at.
void ExpectRefusedAt(std::string_view marked, const std::string& message) {
  const MarkedText text = RemoveMarker(marked);
  EXPECT_EQ(SceneError(text.text),
            fmt::format("{}:{}:{}: error: {}", kTestFileName, text.line, text.column, message));
}

#define TRIANGLE_MESH \
  R"("type": "mesh", "positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "triangles": [[0, 1, 2]])"

TEST(NonFiniteGeometry, ATransformTakingPositionsBeyondFloatRangeIsRefused) {
  // [1, 0, 0] * 3e38 + 3e38 overflows; [0, 0, 0] does not.
  ExpectRefusedAt(R"({"objects": [{"type": "mesh", "positions": [[0, 0, 0], @[1, 0, 0], [0, 1, 0]],
      "triangles": [[0, 1, 2]], "transform": {"scale": 3e38, "translate": [3e38, 0, 0]}}]})",
                  "\"positions\"[1] is [inf, 0, 0] after \"transform\", which is not finite");
}

TEST(NonFiniteGeometry, ATransformTakingNormalsBeyondFloatRangeIsRefused) {
  ExpectRefusedAt(R"({"objects": [{)" TRIANGLE_MESH R"(,
      "normals": [[0, 0, 1], [0, 0, 1], @[3e38, 3e38, 1]], "transform": {"scale": 1e-30}}]})",
                  "\"normals\"[2] is [nan, nan, 0] after \"transform\", which is not finite");
}

TEST(NonFiniteGeometry, HugeAndTinyNormalsAreNormalisedNotZeroed) {
  // Their squared lengths overflow or underflow a float; they are fine directions.
  const SceneDescription scene = ParseSceneText(
      R"({"objects": [{"type": "mesh", "positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]],
        "triangles": [[0, 1, 2]], "normals": [[0, 0, 1e30], [0, 3e-30, 0], [1, 1, 0]]}]})",
      kTestFileName, ".");
  ASSERT_EQ(scene.meshes.size(), 1u);
  const std::vector<Vec3>& normals = scene.meshes[0].normals;
  EXPECT_TRUE(normals[0] == Vec3(0, 0, 1));
  EXPECT_TRUE(normals[1] == Vec3(0, 1, 0));
  EXPECT_NEAR(Length(normals[2]), 1, 1e-6f);
}

TEST(NonFiniteGeometry, AVelocityThatSweepsBeyondFloatRangeIsRefused) {
  ExpectRefusedAt(R"({"objects": [{"type": "sphere", "center": [1e38, 0, 0], "radius": 1,
    "velocity": @[3e38, 0, 0]}]})",
                  "\"velocity\" moves sphere \"center\" - \"radius\" to [inf, -1, -1] at shutter "
                  "close (time 1), which is not finite");
  ExpectRefusedAt(R"({"camera": {"shutter": [-2, 0]}, "objects": [{"type": "quad",
    "corner": [0, 0, 0], "edge_u": [1, 0, 0], "edge_v": [0, 1, 0], "velocity": @[0, 0, 2e38]}]})",
                  "\"velocity\" moves quad \"corner\" to [0, 0, -inf] at shutter open (time -2), "
                  "which is not finite");
  ExpectRefusedAt(R"({"camera": {"shutter": [0, 2]}, "objects": [{"type": "triangle",
    "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "velocity": @[0, 3e38, 0]}]})",
                  "\"velocity\" moves triangle vertex 0 to [0, inf, 0] at shutter close (time 2), "
                  "which is not finite");
  ExpectRefusedAt(R"({"objects": [{)" TRIANGLE_MESH R"(,
      "velocity": @[-3e38, 0, 0], "transform": {"translate": [-1e38, 0, 0]}}]})",
                  "\"velocity\" moves mesh vertex 0 to [-inf, 0, 0] at shutter close (time 1), "
                  "which is not finite");
  // The same velocity over a shorter shutter stays in range.
  EXPECT_NO_THROW(ParseSceneText(R"({"objects": [{"type": "sphere", "center": [1e38, 0, 0],
    "radius": 1, "velocity": [3e38, 0, 0]}], "camera": {"shutter": [0, 0.5]}})",
                                 kTestFileName, "."));
}

TEST(NonFiniteGeometry, ShapesWhoseExtentOverflowsAreRefused) {
  ExpectRefusedAt(R"({"objects": [@{"type": "sphere", "center": [3e38, 0, 0], "radius": 2e38}]})",
                  "sphere \"center\" + \"radius\" is [inf, 2e+38, 2e+38], which is not finite");
  ExpectRefusedAt(R"({"objects": [@{"type": "quad", "corner": [0, 0, 0],
    "edge_u": [1e10, 0, 0], "edge_v": [0, 1e10, 0]}]})",
                  "quad normal (\"edge_u\" x \"edge_v\", normalised) is [0, 0, 0]: the edges are "
                  "too long for float precision");
  ExpectRefusedAt(R"({"camera": {"shutter": @[-3e38, 3e38]}})",
                  "\"shutter\" is open for 3e+38 - -3e+38, which is not finite");
}

TEST(NonFiniteGeometry, WhatIsAcceptedWritesBack) {
  // Large but finite everywhere: SceneToJson writes it and it reads back the same.
  const SceneDescription scene = ParseSceneText(
      R"({"objects": [{"type": "mesh", "positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]],
        "triangles": [[0, 1, 2]], "transform": {"scale": 1e38, "translate": [2e38, 0, 0]},
        "velocity": [3e37, 0, 0]}]})",
      kTestFileName, ".");
  const std::string written = SceneToJson(scene);
  EXPECT_EQ(SceneToJson(ParseSceneText(written, "written.json", ".")), written);
}

}  // namespace
}  // namespace adaptrace
