#pragma once
// What several test files need: files and folders, running the real adaptrace binary, small
// scenes with known answers, parse errors at marked places, rendering and comparing films,
// and sample statistics.

#include <adaptrace/render/camera.h>
#include <adaptrace/render/direct_lighting.h>
#include <adaptrace/render/film.h>
#include <adaptrace/render/ray_counts.h>
#include <adaptrace/render/renderer.h>
#include <adaptrace/render/scene.h>
#include <adaptrace/scene/scene_description.h>
#include <adaptrace/scene/scene_file.h>
#include <adaptrace/util/errors.h>
#include <adaptrace/util/located_json.h>
#include <adaptrace/util/random.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <ostream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace adaptrace::testing {

// ---- Errors ------------------------------------------------------------------------------

// The message of the InputError that `action` throws, or "(no error)".
inline std::string ErrorOf(const std::function<void()>& action) {
  try {
    action();
  } catch (const InputError& error) {
    return error.what();
  }
  return "(no error)";
}

// ---- Files and folders -----------------------------------------------------------------

// The whole file as bytes ("" when it cannot be read).
inline std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void WriteText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// A fresh, empty folder under the test output folder (kept after the test, to look at).
inline std::filesystem::path FreshFolder(const std::string& name) {
  const std::filesystem::path folder = std::filesystem::path(ADAPTRACE_TEST_OUTPUT) / name;
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  return folder;
}

// The documented example scene (tests/data/scenes/example.json) copied into `folder` with
// the mesh file it refers to; returns the scene's path.
inline std::filesystem::path DocumentedExampleScene(const std::filesystem::path& folder) {
  std::filesystem::copy_file(std::filesystem::path(ADAPTRACE_TEST_DATA) / "scenes" / "example.json",
                             folder / "example.json");
  WriteText(folder / "tetrahedron.obj",
            "v 0 0 0\nv 1 0 0\nv 0 0 1\nv 0 1 0\n"
            "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  return folder / "example.json";
}

// A fresh folder under the temporary directory, unique per process and instance, removed
// when it goes out of scope.
class ScratchDir {
 public:
  ScratchDir() {
    static std::atomic<int> counter{0};
    path_ = std::filesystem::path(::testing::TempDir()) /
            ("adaptrace_test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  // Writes `contents` to the file `name` in the folder; returns its path.
  std::filesystem::path Write(const std::string& name, const std::string& contents) const {
    const std::filesystem::path file = path_ / name;
    WriteText(file, contents);
    return file;
  }
  // Every entry's name, sorted, hidden ones (temporary files) included.
  std::vector<std::string> Entries() const {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(path_))
      names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

 private:
  std::filesystem::path path_;
};

// A fresh folder under the test output folder named after the running test
// (<under>/<suite>.<test>), since CTest runs tests in parallel.
inline std::filesystem::path FreshTestFolder(const std::string& under) {
  const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string(test->test_suite_name()) + "." + test->name();
  std::replace(name.begin(), name.end(), '/', '_');
  return FreshFolder(under + "/" + name);
}

// ---- The adaptrace binary --------------------------------------------------------------

struct CliRun {
  int exit_code = -1;
  std::string out, err;
};

// Runs `adaptrace ARGUMENTS` (a shell-quoted string) with its output captured in `folder`.
inline CliRun RunCli(const std::string& arguments, const std::filesystem::path& folder) {
  const std::filesystem::path out = folder / "cli.stdout", err = folder / "cli.stderr";
  const std::string command = fmt::format("'{}' {} >'{}' 2>'{}' </dev/null", ADAPTRACE_CLI,
                                          arguments, out.string(), err.string());
  const int status = std::system(command.c_str());
  CliRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = ReadText(out);
  run.err = ReadText(err);
  return run;
}

// Files in `folder` other than the captured output (and scene files the test wrote).
inline int OutputFileCount(const std::filesystem::path& folder) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    if (name != "cli.stdout" && name != "cli.stderr" && name.rfind("scene", 0) != 0) ++count;
  }
  return count;
}

// ---- Scenes with known answers ---------------------------------------------------------

// A camera at the origin looking down -z with a 90 degree field of view.
inline SceneDescription EmptyScene(int width = 8, int height = 8) {
  SceneDescription scene;
  scene.name = "test";
  scene.camera.eye = {0, 0, 0};
  scene.camera.target = {0, 0, -1};
  scene.camera.up = {0, 1, 0};
  scene.camera.vertical_fov_degrees = 90;
  scene.image = {width, height};
  scene.materials.push_back(Material{.name = "white", .diffuse = Rgb(0.5f)});
  return scene;
}

inline Material Emitter(Rgb radiance = Rgb(1.0f)) {
  return Material{.name = "emitter", .diffuse = Rgb(0.0f), .emission = radiance};
}

// Soft shadows at one shading point: a quad light facing down and, optionally, a large
// occluder in the plane y = 1 covering x in [0, 10]. With the occluder, all of the light is
// visible from (-3, 0, 0), none of it from (5, 0, 0) and half from (0, 0, 0).
inline const QuadLight kLight{{-1, 2, -1}, {2, 0, 0}, {0, 0, 2}, Rgb(3.0f, 2.0f, 1.0f)};
inline const Material kGrey{.name = "grey", .diffuse = Rgb(0.8f, 0.6f, 0.4f)};
inline SceneDescription LightScene(bool occluder) {
  SceneDescription d = EmptyScene();
  d.materials = {kGrey};
  d.quad_lights.push_back(kLight);
  if (occluder) d.quads.push_back({{0, 1, -10}, {0, 0, 20}, {10, 0, 0}, 0});
  return d;
}

// A shading point at `p` with geometric and shading normal `n`.
inline ShadingPoint PointAt(const Vec3& p, const Vec3& n, const Material& m) {
  return {p, n, p, n, &m, 0.0f};
}

// Where the pinhole ray through `film` meets the plane z = -depth in front of EmptyScene's
// camera (at the origin, looking down -z).
inline Vec3 FilmToPlane(const Camera& camera, Vec2 film, float depth) {
  const Ray r = camera.GenerateRay({film});
  return r.origin + r.direction * (depth / -r.direction.z);
}

// ---- Parse errors at a marked place -----------------------------------------------------

// The file name that SceneError and JsonError give the text, as their messages start.
inline constexpr char kTestFileName[] = "test.json";

// A text with '@' right before the token an error must point at: the text without the '@',
// and the token's line and column (counting characters, not bytes).
struct MarkedText {
  std::string text;
  int line = 1;
  int column = 1;
};

inline MarkedText RemoveMarker(std::string_view marked) {
  MarkedText result;
  const size_t marker = marked.find('@');
  EXPECT_NE(marker, std::string_view::npos) << "test text has no @ marker: " << marked;
  for (size_t i = 0; i < marker && i < marked.size(); ++i) {
    if (marked[i] == '\n') {
      ++result.line;
      result.column = 1;
    } else if ((static_cast<unsigned char>(marked[i]) & 0xC0) != 0x80) {
      ++result.column;
    }
  }
  result.text = std::string(marked.substr(0, marker)) +
                std::string(marker < marked.size() ? marked.substr(marker + 1) : "");
  return result;
}

// What ParseSceneText throws for `text` read as kTestFileName, or "" (and a failure) if it
// accepts it.
inline std::string SceneError(const std::string& text,
                              const std::filesystem::path& base_dir = ".") {
  try {
    ParseSceneText(text, kTestFileName, base_dir);
  } catch (const InputError& error) {
    return error.what();
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return "";
}

// The same for ParseLocatedJson.
inline std::string JsonError(const std::string& text) {
  try {
    ParseLocatedJson(text, kTestFileName);
  } catch (const InputError& error) {
    return error.what();
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return "";
}

// A case of a parameterised test of refused input.
struct BadInput {
  const char* name;
  const char* marked_text;  // '@' marks where the error must point
  std::vector<std::string> keywords;
};

inline void PrintTo(const BadInput& input, std::ostream* out) { *out << input.name; }

// `message` points at the marked place of kTestFileName and says every keyword.
inline void ExpectLocatedError(const std::string& message, const MarkedText& marked,
                               const std::vector<std::string>& keywords) {
  const std::string prefix =
      fmt::format("{}:{}:{}: error: ", kTestFileName, marked.line, marked.column);
  EXPECT_TRUE(message.starts_with(prefix)) << "expected prefix " << prefix << "\n got " << message;
  for (const std::string& keyword : keywords) {
    EXPECT_NE(message.find(keyword), std::string::npos)
        << "message lacks \"" << keyword << "\": " << message;
  }
}

// ---- Rendering and comparing -----------------------------------------------------------

inline RenderResult RenderWith(const Scene& scene, const RenderSettings& settings, uint64_t seed,
                               int threads = 1, int tile_size = 16) {
  RenderOptions options;
  options.settings = settings;
  options.threads = threads;
  options.tile_size = tile_size;
  options.seed = seed;
  return Render(scene, options);
}

inline bool SameBits(const Rgb& a, const Rgb& b) { return std::memcmp(&a, &b, sizeof(Rgb)) == 0; }

// The same size and every pixel's colour the same bits.
inline bool SameBits(const Film& a, const Film& b) {
  if (a.width() != b.width() || a.height() != b.height()) return false;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x)
      if (!SameBits(a.colour(x, y), b.colour(x, y))) return false;
  return true;
}

// How much of a feature a render keeps: the least-squares amplitude of (reference -
// featureless) in (render - featureless), over all pixels and channels (1 = all of it).
inline double FeatureKept(const Film& render, const Film& reference, const Film& featureless) {
  double along = 0, norm = 0;
  for (int y = 0; y < render.height(); ++y)
    for (int x = 0; x < render.width(); ++x) {
      const Rgb f = reference.colour(x, y) - featureless.colour(x, y);
      const Rgb g = render.colour(x, y) - featureless.colour(x, y);
      along += Dot(f, g), norm += Dot(f, f);
    }
  return along / norm;
}

inline void ExpectSameCounts(const PixelCounts& a, const PixelCounts& b,
                             const std::string& where = "") {
  EXPECT_EQ(a.rays.camera, b.rays.camera) << where;
  EXPECT_EQ(a.rays.shadow, b.rays.shadow) << where;
  EXPECT_EQ(a.rays.reflection, b.rays.reflection) << where;
  EXPECT_EQ(a.rays.refraction, b.rays.refraction) << where;
  EXPECT_EQ(a.nonfinite, b.nonfinite) << where;
  for (int e = 0; e < kEffectCount; ++e) {
    EXPECT_EQ(a.effects[e].points, b.effects[e].points) << where << " effect " << e;
    EXPECT_EQ(a.effects[e].refined, b.effects[e].refined) << where << " effect " << e;
    EXPECT_EQ(a.effects[e].rays, b.effects[e].rays) << where << " effect " << e;
    EXPECT_EQ(a.effects[e].max_rays_per_point, b.effects[e].max_rays_per_point)
        << where << " effect " << e;
  }
}

// The per-pixel counts in the film add up to the render's totals.
inline void ExpectFilmSumsToTotals(const RenderResult& result) {
  const Film& film = result.film;
  RenderCounts sum;
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) {
      sum.rays += film.rays(x, y);
      for (Effect e : kAllEffects)
        if (film.tracks(e)) sum.effect(e) += film.effect(e, x, y);
    }
  EXPECT_EQ(sum.rays.camera, result.counts.rays.camera);
  EXPECT_EQ(sum.rays.shadow, result.counts.rays.shadow);
  EXPECT_EQ(sum.rays.reflection, result.counts.rays.reflection);
  EXPECT_EQ(sum.rays.refraction, result.counts.rays.refraction);
  EXPECT_EQ(sum.rays.total(), result.rays().total());
  for (Effect e : kAllEffects) {
    if (!film.tracks(e)) continue;
    EXPECT_EQ(sum.effect(e).points, result.counts.effect(e).points) << EffectName(e);
    EXPECT_EQ(sum.effect(e).rays, result.counts.effect(e).rays) << EffectName(e);
    EXPECT_EQ(sum.effect(e).refined, result.counts.effect(e).refined) << EffectName(e);
    EXPECT_EQ(sum.effect(e).max_rays_per_point, result.counts.effect(e).max_rays_per_point)
        << EffectName(e);
  }
}

// Default settings but for `effect`, which uses `method` with `rays` rays.
inline RenderSettings WithEffect(Effect effect, Method method, int rays) {
  RenderSettings settings;
  settings[effect].method = method;
  settings[effect].rays = rays;
  return settings;
}

// "(r, g, b)", for messages.
inline std::string Describe(const Vec3& v) { return fmt::format("({}, {}, {})", v.x, v.y, v.z); }

// ---- Statistics ------------------------------------------------------------------------

// Two-sided: a correct estimator fails a kSigmas test with probability 6e-5.
inline constexpr double kSigmas = 4;

// Mean of a sample, with its standard error.
class Moments {
 public:
  void Add(double v) { sum_ += v, sum2_ += v * v, ++n_; }
  int64_t count() const { return n_; }
  double mean() const { return sum_ / n_; }
  double variance() const { return std::max(0.0, (sum2_ - sum_ * sum_ / n_) / (n_ - 1)); }
  double standard_error() const { return std::sqrt(variance() / n_); }

 private:
  double sum_ = 0, sum2_ = 0;
  int64_t n_ = 0;
};

// Errors of many independent estimates: bias and mean squared error, each with its
// standard error.
struct ErrorStats {
  Moments error, squared;
  void Add(double e) { error.Add(e), squared.Add(e * e); }
  double Mse() const { return squared.mean(); }
  double Rmse() const { return std::sqrt(Mse()); }
};

// RMSE(a) / RMSE(b) and its standard error: relative errors of the MSEs add in quadrature
// and halve under the square root.
struct Ratio {
  double value, standard_error;
};
inline Ratio RmseRatio(const ErrorStats& a, const ErrorStats& b) {
  const double r = std::sqrt(a.Mse() / b.Mse());
  const double rel_a = a.squared.standard_error() / a.Mse();
  const double rel_b = b.squared.standard_error() / b.Mse();
  return {r, 0.5 * r * std::sqrt(rel_a * rel_a + rel_b * rel_b)};
}

// Irradiance at `point` (normal `normal`) from a light of radiance 1 by sampling the solid
// angle that `light` (a SphericalRectangle or SphericalTriangle) subtends there: the
// estimates solid_angle * max(0, cos) of `samples` directions, whose mean is unbiased.
template <class SolidAngleSampler>
Moments SolidAngleIrradiance(const SolidAngleSampler& light, const Vec3& point, const Vec3& normal,
                             const RandomStream& random, int samples) {
  Moments estimates;
  for (int k = 0; k < samples; ++k) {
    const Vec3 w = Normalize(light.Sample(random.Uniform2D(k)) - point);
    estimates.Add(light.solid_angle() * std::max(0.0f, Dot(w, normal)));
  }
  return estimates;
}

// ---- GoogleTest ------------------------------------------------------------------------

// Names parameterised tests after their case's `name` member: the last argument of
// INSTANTIATE_TEST_SUITE_P. An object, not a template, so that it needs no <Case>.
struct CaseNameOf {
  template <class Case>
  std::string operator()(const ::testing::TestParamInfo<Case>& info) const {
    return info.param.name;
  }
};
inline constexpr CaseNameOf CaseName{};

}  // namespace adaptrace::testing
