// Speed of each distributed effect at uniform N rays (issue 3, "Speed"): one small built-in
// scene per effect, rendered end to end, against raw Embree tracing exactly the same rays.
//
//   build/adaptrace_effects_bench [--effects aa,shadows,glossy,motion,dof]
//                                 [--width 160 --height 120] [--rays 256] [--threads 1]
//                                 [--repeats 3] [--reference-rays 1024] [--no-error]
//                                 [--markdown]
//
// Per effect:
//   render     Render() end to end: wall time and, with one thread, the thread's CPU time
//              (each the fastest of --repeats), rays by kind from the film, rays/s. Rates and
//              shares use CPU time with one thread (other processes on a shared machine
//              barely move it) and wall time with more.
//   raw Embree the same rays, recorded during one extra one-thread render with
//              bench::RayRecording (ray_recorder.h) and replayed with no shading, the same calls
//              (packets as 8-wide packets, single rays one at a time), on --threads threads.
//              Renders, replays and the incoherent rays below alternate; every share is
//              the median over the repeats of the ratio of runs made back to back (this
//              host's speed drifts by tens of percent over seconds, which a ratio of two
//              fastest runs made apart would take in).
//   Embree %   replay time / render time: the share of the render spent in Embree (ray
//              setup included, hit decoding not). It is also the renderer's rays/s as a
//              share of raw Embree rays/s for the same rays (the issue asks >= 80%); shading
//              (everything else: sampling, hit decoding, BRDFs, light sampling, counting) is
//              100% minus that.
//   raw single the same rays replayed with every query a single-ray call, packets too (the
//              yardstick issue 2 names: a minimal loop with single-ray calls), and the
//              renderer's rays/s as a share of it.
//   error      relMSE and RMSE against a converged reference (the effect's uniform method,
//              stratified for aa, at --reference-rays), cached like `adaptrace compare`'s.
// A second table gives raw Embree Mrays/s by kind of query: the replayed closest-hit packets
// (camera rays, glossy lobe samples), single closest-hit rays, shadow rays (packets and
// single), and incoherent rays (random origins in the scene's
// bounds, random directions for closest hit, random segments inside the bounds for
// occlusion), traced one at a time: the baseline for "incoherent rays are slower". "random
// mix" is the rate of the render's own rays at those incoherent rates (closest-hit rays at the
// random closest rate, shadow rays at the random occlusion rate), and the render's rays/s as
// a share of it: the yardstick for effects whose rays are incoherent (glossy lobes).
//
// Threads default to 1 so the numbers are per core. Only the render is timed in `render`;
// recording, replays and the reference are outside it.

#include <adaptrace/render/renderer.h>
#include <adaptrace/render/scene.h>
#include <adaptrace/report/method_comparison.h>
#include <adaptrace/scene/builtin_scenes.h>
#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>

#include "ray_recorder.h"

namespace adaptrace {
namespace {

struct EffectBench {
  Effect effect;
  const char* scene;  // builtin:NAME
  const char* what;   // the scene change, if any
};

// The paper's figure scenes for the four effects it has; depth of field (its further work)
// on the default scene with a thin lens focused on the target (the spheres' plane).
const EffectBench kBenches[] = {
    {Effect::kAa, "fig3", "scene's 4 uniform shadow rays per point kept"},
    {Effect::kShadows, "fig5", ""},
    {Effect::kGlossy, "fig7", ""},
    {Effect::kMotion, "fig8", ""},
    {Effect::kDof, "default", "aperture radius 0.15, focus on the target"},
};
constexpr float kDofAperture = 0.15f;

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Wall time and the calling thread's CPU time of a run; each the fastest of the runs kept
// (the machine is shared: the minimum is the least disturbed run). With one thread the
// calling thread does all the work (a one-thread arena runs on it), so its CPU time hardly
// moves when other processes compete for the cores, while wall time does.
struct Timing {
  double wall = std::numeric_limits<double>::infinity();
  double cpu = std::numeric_limits<double>::infinity();
  void Keep(const Timing& t) { wall = std::min(wall, t.wall), cpu = std::min(cpu, t.cpu); }
  // The clock the ratios use: CPU time with one thread, wall time with more.
  double Seconds(int threads) const { return threads == 1 ? cpu : wall; }
};

Timing Time(const std::function<void()>& run) {
  const auto start = std::chrono::steady_clock::now();
  const double cpu_start = ThreadCpuSeconds();
  run();
  return {Seconds(start), ThreadCpuSeconds() - cpu_start};
}

Timing Fastest(int repeats, const std::function<void()>& run) {
  Timing best;
  for (int i = 0; i < std::max(1, repeats); ++i) best.Keep(Time(run));
  return best;
}

// Replays `log` once on `threads` threads (split in 1000ths, as the Google Benchmark does),
// as logged or with every query a single ray.
void Replay(const Accelerator& accelerator, const Accelerator::RayLog& log, tbb::task_arena& arena,
            bool single_rays = false) {
  std::atomic<size_t> hits{0};
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, 1000, 10), [&](const auto& r) {
      hits += accelerator.Replay(log, r.begin(), r.end(), single_rays);
    });
  });
}

struct Box {
  Vec3 lo{std::numeric_limits<float>::infinity()};
  Vec3 hi{-std::numeric_limits<float>::infinity()};
  void Add(const Vec3& p) { lo = Min(lo, p), hi = Max(hi, p); }
};

// Everything a ray can hit, over the whole shutter.
Box SceneBounds(const SceneDescription& scene) {
  Box box;
  const CameraDescription& c = scene.camera;
  const auto add_moving = [&](const Vec3& p, const Vec3& velocity) {
    box.Add(p + velocity * c.shutter_open);
    box.Add(p + velocity * c.shutter_close);
  };
  for (const Sphere& s : scene.spheres)
    for (float sign : {-1.0f, 1.0f}) add_moving(s.center + Vec3(sign * s.radius), s.velocity);
  for (const Quad& q : scene.quads)
    for (const Vec3& p :
         {q.corner, q.corner + q.edge_u, q.corner + q.edge_v, q.corner + q.edge_u + q.edge_v})
      add_moving(p, q.velocity);
  for (const QuadLight& l : scene.quad_lights)
    for (const Vec3& p : {l.corner, l.corner + l.edge_u + l.edge_v}) box.Add(p);
  for (const TriangleMesh& m : scene.meshes)
    for (const Vec3& p : m.positions) add_moving(p, m.velocity);
  return box;
}

// Raw Embree on incoherent rays, one at a time: closest hit from a random point in the
// bounds in a uniformly random direction, and occlusion of the segment between two random
// points in the bounds (shadow rays are segments too). Random times over the shutter.
struct IncoherentRates {
  double closest_mrays_per_s = 0, occlusion_mrays_per_s = 0;
  double closest_hit_share = 0, occluded_share = 0;
};

// The random rays, made once, and one timed trace of each kind.
class IncoherentRays {
 public:
  IncoherentRays(const Scene& scene, int count) : accelerator_(scene.accelerator()) {
    const Box box = SceneBounds(scene.description());
    const RandomStream random(0x1c0e7e47);
    const auto point = [&](int i, uint32_t dimension) {
      return Vec3(box.lo.x + (box.hi.x - box.lo.x) * random.Uniform(i, dimension),
                  box.lo.y + (box.hi.y - box.lo.y) * random.Uniform(i, dimension + 1),
                  box.lo.z + (box.hi.z - box.lo.z) * random.Uniform(i, dimension + 2));
    };
    closest_.resize(count), segments_.resize(count);
    for (int i = 0; i < count; ++i) {
      const float z = 1 - 2 * random.Uniform(i, 3), phi = 2 * kPi * random.Uniform(i, 4);
      const float r = std::sqrt(std::max(0.0f, 1 - z * z));
      closest_[i].origin = point(i, 0);
      closest_[i].direction = Vec3(r * std::cos(phi), r * std::sin(phi), z);
      closest_[i].time = random.Uniform(i, 5);
      segments_[i].origin = point(i, 6);
      segments_[i].direction = point(i, 9) - segments_[i].origin;  // t in (0, 1) spans it
      segments_[i].tmax = 1;
      segments_[i].time = closest_[i].time;
    }
  }

  IncoherentRates Measure(tbb::task_arena& arena, int threads) const {
    IncoherentRates rates;
    size_t hits = 0;
    const double count = static_cast<double>(closest_.size());
    rates.closest_mrays_per_s =
        count / Time([&] { hits = Trace(closest_, false, arena); }).Seconds(threads) / 1e6;
    rates.closest_hit_share = static_cast<double>(hits) / count;
    rates.occlusion_mrays_per_s =
        count / Time([&] { hits = Trace(segments_, true, arena); }).Seconds(threads) / 1e6;
    rates.occluded_share = static_cast<double>(hits) / count;
    return rates;
  }

 private:
  size_t Trace(const std::vector<Ray>& rays, bool occlusion, tbb::task_arena& arena) const {
    std::atomic<size_t> total{0};
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, rays.size(), 4096), [&](const auto& r) {
        size_t n = 0;
        for (size_t i = r.begin(); i != r.end(); ++i)
          n += occlusion ? accelerator_.OccludedRaw(rays[i]) : accelerator_.IntersectRaw(rays[i]);
        total += n;
      });
    });
    return total.load();
  }

  const Accelerator& accelerator_;
  std::vector<Ray> closest_, segments_;
};

// The median of a run's paired ratios: on a shared host whose speed drifts by tens of
// percent over seconds, a ratio of two runs made back to back is steadier than a ratio of
// two fastest runs made apart.
double Median(std::vector<double> values) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

struct EffectResult {
  const EffectBench* bench = nullptr;
  int width = 0, height = 0;
  RayCounts rays;
  int threads = 1;
  Timing render, replay, replay_single;
  size_t logged_rays = 0;
  // Raw Embree Mrays/s of the replayed rays by kind.
  double packet_mrays_per_s = 0, closest_mrays_per_s = 0, occlusion_mrays_per_s = 0;
  size_t packet_rays = 0, closest_rays = 0, occlusion_rays = 0;
  IncoherentRates incoherent;  // the fastest of the repeats, kind by kind
  // Per repeat, from runs made back to back: replay time / render time (the same calls and
  // single rays), and the render's rays/s / the random mix's.
  std::vector<double> embree_shares, single_shares, mix_shares;
  bool has_error = false;
  double rel_mse = 0, rmse = 0;
  std::string reference_note;

  double pixels() const { return static_cast<double>(width) * height; }
  double render_mrays_per_s() const { return rays.total() / render.Seconds(threads) / 1e6; }
  double raw_mrays_per_s() const { return logged_rays / replay.Seconds(threads) / 1e6; }
  double embree_share() const { return Median(embree_shares); }
  double raw_single_mrays_per_s() const {
    return logged_rays / replay_single.Seconds(threads) / 1e6;
  }
  double single_share() const { return Median(single_shares); }
  double mix_share() const { return Median(mix_shares); }
  double incoherent_mix_mrays_per_s() const { return MixMraysPerS(incoherent); }
  // The render's rays as if each were incoherent: closest-hit rays (camera, reflection,
  // refraction) at the random closest-hit rate, shadow rays at the random occlusion rate.
  double MixMraysPerS(const IncoherentRates& rates) const {
    const double closest = static_cast<double>(rays.camera + rays.reflection + rays.refraction);
    const double seconds = closest / rates.closest_mrays_per_s +
                           static_cast<double>(rays.shadow) / rates.occlusion_mrays_per_s;
    return static_cast<double>(rays.total()) / seconds;
  }
};

struct Options {
  int width = 160, height = 120, rays = 256, threads = 1, repeats = 3;
  int reference_rays = 1024, reference_threads = 0, incoherent_rays = 1 << 20;
  bool no_error = false, render_only = false, markdown = false;
  std::string cache = "build/reference-cache";
};

EffectResult RunEffect(const EffectBench& bench, const Options& o) {
  SceneDescription description = MakeBuiltinScene(bench.scene);
  description.image = {o.width, o.height};
  if (bench.effect == Effect::kDof) description.camera.aperture_radius = kDofAperture;
  // The scene's own settings, with its effect uniform at N rays (as the quality bench).
  RenderSettings settings = description.render;
  settings[bench.effect].method = Method::kUniform;
  settings[bench.effect].rays = o.rays;
  const Scene scene(description);
  RenderOptions options;
  options.settings = settings;
  options.threads = o.threads;

  EffectResult result;
  result.bench = &bench;
  result.width = o.width, result.height = o.height;
  result.threads = o.threads;
  const Accelerator& accelerator = scene.accelerator();
  std::optional<RenderResult> last;
  const auto render = [&] { last = Render(scene, options); };
  if (o.render_only) {
    result.render = Fastest(o.repeats, render);
    result.rays = last->rays();
    return result;
  }

  // Every ray of one render, on one thread: the ray log is per thread, and a one-thread
  // arena runs the render on the calling thread.
  Accelerator::RayLog log;
  {
    RenderOptions recording = options;
    recording.threads = 1;
    const bench::RayRecording recorder(&log);
    Render(scene, recording);
  }
  result.logged_rays = log.size();
  // Renders, replays and incoherent rays alternate, so each ratio compares runs made under
  // the same machine load.
  tbb::task_arena arena(o.threads);
  const IncoherentRays incoherent(scene, o.incoherent_rays);
  for (int i = 0; i < o.repeats; ++i) {
    const Timing rendered = Time(render);
    const Timing replayed = Time([&] { Replay(accelerator, log, arena); });
    const Timing single = Time([&] { Replay(accelerator, log, arena, true); });
    const IncoherentRates rates = incoherent.Measure(arena, o.threads);
    result.render.Keep(rendered), result.replay.Keep(replayed), result.replay_single.Keep(single);
    result.rays = last->rays();
    const double render_seconds = rendered.Seconds(o.threads);
    result.embree_shares.push_back(replayed.Seconds(o.threads) / render_seconds);
    result.single_shares.push_back(single.Seconds(o.threads) / render_seconds);
    result.mix_shares.push_back(static_cast<double>(result.rays.total()) / render_seconds / 1e6 /
                                result.MixMraysPerS(rates));
    IncoherentRates& best = result.incoherent;
    best.closest_hit_share = rates.closest_hit_share;
    best.occluded_share = rates.occluded_share;
    best.closest_mrays_per_s = std::max(best.closest_mrays_per_s, rates.closest_mrays_per_s);
    best.occlusion_mrays_per_s = std::max(best.occlusion_mrays_per_s, rates.occlusion_mrays_per_s);
  }
  {  // The same rays by kind: closest-hit packets, single closest hits, shadow rays.
    Accelerator::RayLog part;
    const auto replay_part = [&](size_t* rays) {
      *rays = part.size();
      const double seconds =
          Fastest(o.repeats, [&] { Replay(accelerator, part, arena); }).Seconds(o.threads);
      return *rays ? *rays / seconds / 1e6 : 0.0;
    };
    part.packets = std::move(log.packets);
    result.packet_mrays_per_s = replay_part(&result.packet_rays);
    part.packets = {};
    part.closest = std::move(log.closest);
    result.closest_mrays_per_s = replay_part(&result.closest_rays);
    part.closest = {};
    part.occlusion = std::move(log.occlusion);
    part.occlusion_packets = std::move(log.occlusion_packets);
    result.occlusion_mrays_per_s = replay_part(&result.occlusion_rays);
  }

  if (!o.no_error) {
    RenderOptions reference_options = options;
    reference_options.threads = o.reference_threads;  // the image does not depend on it
    bool rendered = false;
    const auto start = std::chrono::steady_clock::now();
    const Image reference = ReferenceImage(scene, bench.effect, {o.reference_rays, o.cache},
                                           reference_options, &rendered);
    result.reference_note = fmt::format(
        "{} {} rays, {} ({:.1f} s)", bench.effect == Effect::kAa ? "stratified" : "uniform",
        o.reference_rays, rendered ? "rendered" : "cached", Seconds(start));
    const ImageErrors errors = CompareImages(last->film.ToImage(), reference);
    result.has_error = true;
    result.rel_mse = errors.rel_mse;
    result.rmse = errors.rmse;
  }
  return result;
}

std::string LoadAverage() {
  std::ifstream file("/proc/loadavg");
  double one = 0, five = 0, fifteen = 0;
  if (!(file >> one >> five >> fifteen)) return "unknown";
  return fmt::format("{:.2f} {:.2f} {:.2f}", one, five, fifteen);
}

void PrintTables(const std::vector<EffectResult>& results, const Options& o) {
  const bool md = o.markdown;
  // Columns separated by " | " in markdown, by spaces otherwise.
  std::vector<size_t> widths;  // of the header being printed: plain columns fit it
  const auto row = [&](const std::vector<std::string>& cells) {
    if (widths.size() != cells.size())
      for (const std::string& cell : cells) widths.push_back(cell.size());
    std::string line = md ? "| " : "";
    for (size_t i = 0; i < cells.size(); ++i) {
      if (md)
        line += cells[i] + " |" + (i + 1 < cells.size() ? " " : "");
      else
        line += i == 0 ? fmt::format("{:<8}", cells[i])
                       : fmt::format(" {:>{}}", cells[i], std::max<size_t>(10, widths[i]));
    }
    fmt::print("{}\n", line);
  };
  const auto rule = [&](size_t columns) {
    if (!md) return;
    std::string line = "|";
    for (size_t i = 0; i < columns; ++i) line += "---|";
    fmt::print("{}\n", line);
  };
  const auto error = [](const EffectResult& r, double value) {
    return r.has_error ? fmt::format("{:.2e}", value) : std::string("-");
  };

  fmt::print(
      "\nRender vs raw Embree, uniform {} rays, {}x{}, {} thread(s), times the fastest of {}, "
      "shares the median of as many back-to-back pairs; from {}\n\n",
      o.rays, o.width, o.height, o.threads, o.repeats,
      o.threads == 1 ? "thread CPU time" : "wall time");
  const std::vector<std::string> header = {"effect",
                                           "scene",
                                           "wall s",
                                           "cpu s",
                                           "rays/px",
                                           "camera",
                                           "shadow",
                                           "refl+refr",
                                           "Mrays/s",
                                           "raw Mrays/s",
                                           "Embree %",
                                           "shading %",
                                           "raw single Mrays/s",
                                           "of single %",
                                           "relMSE",
                                           "RMSE"};
  row(header);
  rule(header.size());
  for (const EffectResult& r : results) {
    const bool replayed = r.logged_rays > 0;
    row({std::string(EffectName(r.bench->effect)), r.bench->scene,
         fmt::format("{:.3f}", r.render.wall),
         r.threads == 1 ? fmt::format("{:.3f}", r.render.cpu) : "-",
         fmt::format("{:.1f}", r.rays.total() / r.pixels()), fmt::format("{}", r.rays.camera),
         fmt::format("{}", r.rays.shadow), fmt::format("{}", r.rays.reflection + r.rays.refraction),
         fmt::format("{:.2f}", r.render_mrays_per_s()),
         replayed ? fmt::format("{:.2f}", r.raw_mrays_per_s()) : "-",
         replayed ? fmt::format("{:.0f}", 100 * r.embree_share()) : "-",
         replayed ? fmt::format("{:.0f}", 100 * (1 - r.embree_share())) : "-",
         replayed ? fmt::format("{:.2f}", r.raw_single_mrays_per_s()) : "-",
         replayed ? fmt::format("{:.0f}", 100 * r.single_share()) : "-", error(r, r.rel_mse),
         error(r, r.rmse)});
  }
  if (results.empty() || results[0].logged_rays == 0) return;

  fmt::print(
      "\nRaw Embree Mrays/s by kind, {} thread(s): the replayed rays of each render, "
      "and {} incoherent rays (hit/occluded share in brackets)\n\n",
      o.threads, o.incoherent_rays);
  const std::vector<std::string> kinds = {"effect",         "scene",        "closest packets",
                                          "single closest", "shadow occl.", "random closest",
                                          "random occl.",   "random mix",   "render of mix %"};
  widths.clear();
  row(kinds);
  rule(kinds.size());
  const auto rate = [](size_t n, double mrays) {
    return n ? fmt::format("{:.2f}", mrays) : std::string("-");
  };
  for (const EffectResult& r : results)
    row({std::string(EffectName(r.bench->effect)), r.bench->scene,
         rate(r.packet_rays, r.packet_mrays_per_s), rate(r.closest_rays, r.closest_mrays_per_s),
         rate(r.occlusion_rays, r.occlusion_mrays_per_s),
         fmt::format("{:.2f} ({:.0f}%)", r.incoherent.closest_mrays_per_s,
                     100 * r.incoherent.closest_hit_share),
         fmt::format("{:.2f} ({:.0f}%)", r.incoherent.occlusion_mrays_per_s,
                     100 * r.incoherent.occluded_share),
         fmt::format("{:.2f}", r.incoherent_mix_mrays_per_s()),
         fmt::format("{:.0f}", 100 * r.mix_share())});

  fmt::print("\n");
  for (const EffectResult& r : results) {
    if (r.logged_rays != r.rays.total())
      fmt::print("warning: {}: the ray log has {} rays, the film counted {}\n",
                 EffectName(r.bench->effect), r.logged_rays, r.rays.total());
    if (*r.bench->what) fmt::print("{}: {}\n", EffectName(r.bench->effect), r.bench->what);
    if (!r.reference_note.empty())
      fmt::print("{} reference: {}\n", EffectName(r.bench->effect), r.reference_note);
  }
}

int Main(int argc, char** argv) {
  CLI::App app{"adaptrace effects benchmark: uniform distributed effects vs raw Embree"};
  Options o;
  std::vector<std::string> effects = {"aa", "shadows", "glossy", "motion", "dof"};
  app.add_option("--effects", effects, "Effects to run")->delimiter(',');
  app.add_option("--width", o.width)->check(CLI::PositiveNumber);
  app.add_option("--height", o.height)->check(CLI::PositiveNumber);
  app.add_option("--rays", o.rays, "N of the uniform method")
      ->check(CLI::Range(1, kMaxRaysPerPoint));
  app.add_option("--threads", o.threads, "Render and replay threads (1: numbers per core)")
      ->check(CLI::PositiveNumber);
  app.add_option("--repeats", o.repeats, "Timed runs of each measurement; the fastest counts")
      ->check(CLI::PositiveNumber);
  app.add_option("--reference-rays", o.reference_rays, "Rays of the converged reference");
  app.add_option("--reference-threads", o.reference_threads, "Threads of the reference (0: all)");
  app.add_option("--cache", o.cache, "Folder for cached references");
  app.add_option("--incoherent-rays", o.incoherent_rays, "Random rays per scene and query kind")
      ->check(CLI::PositiveNumber);
  app.add_flag("--no-error", o.no_error, "Skip the reference and the error columns");
  app.add_flag("--render-only", o.render_only,
               "Only the timed renders (no replay, reference or incoherent rays): for profiling");
  app.add_flag("--markdown", o.markdown, "Print the tables as markdown");
  CLI11_PARSE(app, argc, argv);
  for (const std::string& name : effects)
    if (!FindEffect(name)) {
      fmt::print(stderr, "error: --effects: no effect \"{}\" (aa, shadows, glossy, motion, dof)\n",
                 name);
      return 2;
    }

  fmt::print("load average at start: {}\n", LoadAverage());
  std::vector<EffectResult> results;
  for (const EffectBench& bench : kBenches) {
    if (std::find(effects.begin(), effects.end(), EffectName(bench.effect)) == effects.end())
      continue;
    fmt::print("{} on builtin:{} ...\n", EffectName(bench.effect), bench.scene);
    std::fflush(stdout);
    results.push_back(RunEffect(bench, o));
  }
  PrintTables(results, o);
  fmt::print("load average at end: {}\n", LoadAverage());
  return 0;
}

}  // namespace
}  // namespace adaptrace

int main(int argc, char** argv) { return adaptrace::Main(argc, argv); }
