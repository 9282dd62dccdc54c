// Memory estimates and refusals (memory_budget.h), and the other resource limits: ray
// counts per point, recursion depth, SQM depth; through the library and the real binary.

#include <adaptrace/render/film.h>
#include <adaptrace/scene/builtin_scenes.h>
#include <adaptrace/scene/mesh_loader.h>
#include <adaptrace/util/errors.h>
#include <adaptrace/util/memory_budget.h>
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>

#include "test_support.h"

namespace adaptrace {
namespace {

using testing::FreshFolder;
using testing::OutputFileCount;
using testing::RunCli;

// Sets an environment variable for the scope of a test (and the processes it starts).
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) { setenv(name, value, 1); }
  ~ScopedEnv() { unsetenv(name_); }

 private:
  const char* name_;
};

TEST(MemoryBudget, ParsesMemAvailableFromProcMeminfo) {
  EXPECT_EQ(ParseMemAvailable("MemTotal:       24576000 kB\nMemFree:        20000000 kB\n"
                              "MemAvailable:   22000000 kB\nBuffers:           1000 kB\n"),
            uint64_t{22000000} * 1024);
  EXPECT_EQ(ParseMemAvailable("MemTotal: 100 kB\n"), std::nullopt);
  EXPECT_EQ(ParseMemAvailable("MemAvailable: lots\n"), std::nullopt);
}

// Without a limit: half of MemAvailable (the machine may be shared), else half of the
// physical memory, else no limit.
TEST(MemoryBudget, DefaultsToHalfOfMemAvailable) {
  const MemoryBudget budget =
      DefaultMemoryBudget("MemTotal: 24576000 kB\nMemAvailable: 22000000 kB\n", uint64_t{1} << 40);
  EXPECT_EQ(budget.bytes, uint64_t{11000000} * 1024);
  EXPECT_EQ(budget.source, "half of MemAvailable 21.0 GiB");
  const MemoryBudget physical = DefaultMemoryBudget("MemTotal: 100 kB\n", uint64_t{8} << 30);
  EXPECT_EQ(physical.bytes, uint64_t{4} << 30);
  EXPECT_EQ(physical.source, "half of the physical memory 8.0 GiB");
  EXPECT_EQ(DefaultMemoryBudget("", 0).bytes, ~uint64_t{0});
  // The 16384 x 16384 render of the issue (17 GB) on a shared 24 GB machine is refused.
  SceneDescription scene = MakeBuiltinScene("default");
  scene.image = {16384, 16384};
  EXPECT_THROW(CheckMemory(EstimateRender(scene, scene.render, {}), "builtin:default", budget),
               InputError);
}

// --memory-limit (SetMemoryLimit) wins over the environment.
TEST(MemoryBudget, TheCommandLineLimitWinsOverTheEnvironment) {
  const ScopedEnv limit("ADAPTRACE_MEMORY_LIMIT", "64M");
  SetMemoryLimit(uint64_t{3} << 30);
  const MemoryBudget budget = CurrentMemoryBudget();
  SetMemoryLimit(std::nullopt);
  EXPECT_EQ(budget.bytes, uint64_t{3} << 30);
  EXPECT_EQ(budget.source, "--memory-limit");
  EXPECT_EQ(CurrentMemoryBudget().bytes, uint64_t{64} << 20);
  EXPECT_EQ(CurrentMemoryBudget().source, "ADAPTRACE_MEMORY_LIMIT");
  EXPECT_EQ(ParseByteCount("512M"), uint64_t{512} << 20);
  EXPECT_EQ(ParseByteCount("12X"), std::nullopt);
}

TEST(MemoryBudget, AvailableMemoryIsWhatTheMachineHasOrTheLimit) {
  unsetenv("ADAPTRACE_MEMORY_LIMIT");
  const uint64_t available = AvailableMemory();
  EXPECT_GT(available, uint64_t{1} << 26);  // at least 64 MiB on any machine that runs this
  const double physical = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * sysconf(_SC_PAGE_SIZE);
  EXPECT_LE(static_cast<double>(available), physical);
  {
    const ScopedEnv limit("ADAPTRACE_MEMORY_LIMIT", "64M");
    EXPECT_EQ(AvailableMemory(), uint64_t{64} << 20);
  }
  {
    const ScopedEnv limit("ADAPTRACE_MEMORY_LIMIT", "2G");
    EXPECT_EQ(AvailableMemory(), uint64_t{2} << 30);
  }
  {
    const ScopedEnv limit("ADAPTRACE_MEMORY_LIMIT", "1000");
    EXPECT_EQ(AvailableMemory(), 1000u);
  }
  for (const char* bad : {"lots", "12X", "-5", "99999999999999999999G"}) {
    const ScopedEnv limit("ADAPTRACE_MEMORY_LIMIT", bad);
    EXPECT_THROW(AvailableMemory(), InputError) << bad;
  }
}

SceneDescription SceneOfSize(int width, int height) {
  SceneDescription scene = MakeBuiltinScene("default");
  scene.image = {width, height};
  return scene;
}

TEST(MemoryBudget, RenderEstimateCoversTheFilmAndGrowsWithPixelsEffectsAndOutputs) {
  const SceneDescription small = SceneOfSize(100, 100), large = SceneOfSize(1000, 1000);
  RenderSettings plain;
  const double a = EstimateRender(small, plain, {}).Total();
  const double b = EstimateRender(large, plain, {}).Total();
  // Geometry is the same; the image part scales with the pixels.
  EXPECT_GT(b, 90 * a);
  // At least what the film and its image copy really hold.
  const double film_and_image =
      1e6 * (sizeof(Rgb) + sizeof(BasicRayCounts<uint32_t>) + sizeof(Rgb) + 5 * sizeof(float));
  EXPECT_GE(b, film_and_image);
  RenderSettings effects;
  effects.aa = {Method::kTum, 64, 0.05f};
  effects.shadows = {Method::kFpm, 64, 0.01f};
  EXPECT_GT(EstimateRender(large, effects, {}).Total(), b + 1e6 * 2 * 16);
  EXPECT_GT(EstimateRender(large, plain, {.png = true, .exr = true, .heatmaps = true}).Total(),
            b + 1e6 * 12);
  // A comparison keeps every run: more than ten renders' worth for ten runs.
  EXPECT_GT(EstimateComparison(large, plain, 10).Total(), 10 * film_and_image);
}

TEST(MemoryBudget, MeshEstimateCoversTenMillionTrianglesWithinThisKindOfMachine) {
  const double bytes = MeshBytes(5'000'000, 10'000'000);
  EXPECT_GT(bytes, 10e6 * 3 * sizeof(uint32_t) * 2);  // more than our and Embree's indices
  EXPECT_LT(bytes, 8.0 * (uint64_t{1} << 30));        // fits in 24 GiB with room to spare
  SceneDescription scene = SceneOfSize(10, 10);
  scene.meshes.push_back(TriangleMesh{});
  scene.meshes.back().positions.resize(1000);
  scene.meshes.back().triangles.resize(2000);
  EXPECT_GT(SceneGeometryBytes(scene), SceneGeometryBytes(SceneOfSize(10, 10)));
}

TEST(MemoryBudget, RefusesWithTheBreakdownWhenTheEstimateExceedsWhatIsAvailable) {
  MemoryEstimate estimate;
  estimate.Add("film", 3.0 * (1 << 30));
  estimate.Add("EXR", 1.0 * (1 << 30));
  EXPECT_NO_THROW(CheckMemory(estimate, "scene.json", {uint64_t{5} << 30, "test"}));
  try {
    CheckMemory(estimate, "scene.json", {uint64_t{2} << 30, "half of MemAvailable 4.0 GiB"});
    FAIL() << "no refusal";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "scene.json: error: not enough memory: this needs about 4.0 GiB (film 3.0 GiB, EXR "
              "1.0 GiB), but the memory budget is 2.0 GiB (half of MemAvailable 4.0 GiB); "
              "nothing was written. To allow more, give render --memory-limit SIZE or set "
              "ADAPTRACE_MEMORY_LIMIT=SIZE (e.g. 8G)");
  }
}

TEST(MemoryBudget, MeshLoaderRefusesAMeshThatDoesNotFit) {
  const auto folder = FreshFolder("memory_budget_mesh");
  const auto path = folder / "two.obj";
  std::ofstream(path) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n";
  EXPECT_EQ(LoadMeshFile(path, {}, 0).triangles.size(), 2u);
  const ScopedEnv limit("ADAPTRACE_MEMORY_LIMIT", "100");
  try {
    LoadMeshFile(path, {}, 0);
    FAIL() << "no refusal";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(path.string() + ": error: not enough memory", 0), 0u) << message;
    EXPECT_NE(message.find("2 triangles and their BVH"), std::string::npos) << message;
  }
}

// ----------------------------------------------------------------------------------------
// Through the real binary: refused, non-zero exit, nothing written.

TEST(MemoryBudgetCli, RenderThatDoesNotFitIsRefusedBeforeAnythingIsWritten) {
  const auto folder = FreshFolder("memory_budget_cli_render");
  const ScopedEnv limit("ADAPTRACE_MEMORY_LIMIT", "64M");
  const auto run = RunCli("render --width 2000 --height 2000 -o '" + (folder / "out.png").string() +
                              "' --exr '" + (folder / "out.exr").string() + "' --heatmap '" +
                              (folder / "heat.png").string() + "' --aa tum",
                          folder);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(
      run.err.rfind("adaptrace: error: builtin:default: not enough memory: this needs about", 0),
      0u)
      << run.err;
  EXPECT_NE(run.err.find("the memory budget is 64.0 MiB (ADAPTRACE_MEMORY_LIMIT)"),
            std::string::npos)
      << run.err;
  EXPECT_NE(run.err.find("--memory-limit"), std::string::npos) << run.err;
  EXPECT_EQ(OutputFileCount(folder), 0) << "a refused run left a file behind";
  // The same render at a size that fits runs.
  const auto small = RunCli(
      "render -q --width 32 --height 24 -o '" + (folder / "small.png").string() + "'", folder);
  EXPECT_EQ(small.exit_code, 0) << small.err;
  EXPECT_TRUE(std::filesystem::exists(folder / "small.png"));
}

TEST(MemoryBudgetCli, MeshThatDoesNotFitIsRefusedWithItsFileName) {
  const auto folder = FreshFolder("memory_budget_cli_mesh");
  std::ofstream(folder / "scene-mesh.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  std::ofstream(folder / "scene.json")
      << R"({"objects": [{"type": "mesh", "file": "scene-mesh.obj"}]})";
  const ScopedEnv limit("ADAPTRACE_MEMORY_LIMIT", "100");
  const auto run = RunCli("render '" + (folder / "scene.json").string() + "' -o '" +
                              (folder / "out.png").string() + "'",
                          folder);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("cannot load mesh \"scene-mesh.obj\": not enough memory"),
            std::string::npos)
      << run.err;
  EXPECT_EQ(OutputFileCount(folder), 0);
}

// No limit set: the real MemAvailable. 16384 x 16384 with every run of a comparison kept is
// hundreds of GiB, more than any machine this runs on.
TEST(MemoryBudgetCli, ComparisonThatDoesNotFitInThisMachineIsRefusedBeforeTheFolderExists) {
  unsetenv("ADAPTRACE_MEMORY_LIMIT");
  const auto folder = FreshFolder("memory_budget_cli_compare");
  const auto out = folder / "report";
  const auto run = RunCli(
      "compare builtin:fig5 --effect shadows --width 16384 --height 16384 "
      "--no-cache -q --out '" +
          out.string() + "'",
      folder);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("adaptrace: error: builtin:fig5: not enough memory"), std::string::npos)
      << run.err;
  EXPECT_NE(run.err.find("runs' films and images"), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(MemoryBudgetCli, FiguresThatDoNotFitAreRefusedBeforeTheFolderExists) {
  const auto folder = FreshFolder("memory_budget_cli_figures");
  const auto out = folder / "figures";
  const ScopedEnv limit("ADAPTRACE_MEMORY_LIMIT", "16M");
  const auto run = RunCli(
      "figures --only fig3 --width 1000 --height 1000 --no-cache -q --out '" + out.string() + "'",
      folder);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("adaptrace: error: builtin:fig3: not enough memory"), std::string::npos)
      << run.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

// ----------------------------------------------------------------------------------------
// The other limits: absurd ray counts and recursion depths are refused with a message.

struct LimitCase {
  const char* name;
  const char* scene;     // scene file text, or null for the default scene
  const char* command;   // subcommand and flags before the output
  const char* expected;  // part of the message
};

class ResourceLimit : public ::testing::TestWithParam<LimitCase> {};

TEST_P(ResourceLimit, IsRefusedWithAMessageAndNothingWritten) {
  const LimitCase& c = GetParam();
  const auto folder = FreshFolder(std::string("limit_") + c.name);
  std::string scene;
  if (c.scene) {
    std::ofstream(folder / "scene.json") << c.scene;
    scene = " '" + (folder / "scene.json").string() + "'";
  }
  const std::string command = c.command;
  const bool compare = command.rfind("compare", 0) == 0;
  const std::string output = compare ? " --out '" + (folder / "report").string() + "'"
                                     : " -o '" + (folder / "out.png").string() + "'";
  const auto run = RunCli(command + scene + output, folder);
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find(c.expected), std::string::npos) << run.err;
  EXPECT_EQ(OutputFileCount(folder), 0);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, ResourceLimit,
    ::testing::Values(
        LimitCase{"shadow_rays", nullptr, "render --shadows uniform --shadow-rays 1048577",
                  "shadows rays must be"},
        LimitCase{"glossy_rays", nullptr, "render --glossy adaptive --glossy-rays 2000000",
                  "glossy rays must be"},
        LimitCase{"sqm_depth", nullptr, "render --aa sqm --aa-sqm-depth 9",
                  "aa SQM depth must be between 0 and 8, got 9"},
        LimitCase{"scene_rays", R"({"render": {"aa": {"method": "uniform", "rays": 2000000}}})",
                  "render", "scene.json:1:"},
        LimitCase{"max_depth", R"({"max_depth": 1001})", "render", "\"max_depth\" must be"},
        LimitCase{"reference_rays", nullptr,
                  "compare builtin:fig5 --effect shadows --reference-rays 2000000",
                  "--reference-rays: must be 1 to 1048576"},
        LimitCase{"compare_max", nullptr, "compare builtin:fig5 --effect shadows --max 2000000",
                  "--max: the ray count must be 1 to 1048576"}),
    [](const auto& info) { return std::string(info.param.name); });

// The deepest recursion a scene may ask for runs: a ray caught between two facing mirrors
// recurses to max_depth 1000 without running out of stack.
TEST(ResourceLimit, DeepestRecursionBetweenTwoMirrorsRuns) {
  const auto folder = FreshFolder("limit_deep_recursion");
  std::ofstream(folder / "scene.json") << R"({
    "camera": {"eye": [0, 0, 0], "target": [0, 0, -1], "fov": 0.1},
    "image": {"width": 8, "height": 8},
    "max_depth": 1000,
    "materials": {"mirror": {"diffuse": [0, 0, 0], "reflective": [0.99, 0.99, 0.99]}},
    "objects": [
      {"type": "quad", "corner": [-10, -10, -1], "edge_u": [20, 0, 0], "edge_v": [0, 20, 0],
       "material": "mirror"},
      {"type": "quad", "corner": [-10, -10, 1], "edge_u": [20, 0, 0], "edge_v": [0, 20, 0],
       "material": "mirror"}
    ],
    "lights": [{"type": "point", "position": [0, 0, 0.5], "intensity": [1, 1, 1]}]
  })";
  const auto run = RunCli("render '" + (folder / "scene.json").string() + "' --threads 2 -o '" +
                              (folder / "out.png").string() + "' --stats '" +
                              (folder / "stats.json").string() + "'",
                          folder);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string stats = testing::ReadText(folder / "stats.json");
  // 64 camera rays, each reflected 1000 times.
  EXPECT_NE(stats.find("\"reflection\": 64000"), std::string::npos) << stats;
}

}  // namespace
}  // namespace adaptrace
