#include <adaptrace/adaptive/adaptive_motion.h>
#include <adaptrace/adaptive/pixel_methods.h>
#include <adaptrace/adaptive/sqm.h>
#include <adaptrace/render/pixel_estimator.h>
#include <adaptrace/render/sample_streams.h>
#include <adaptrace/util/effect_timer.h>

namespace adaptrace {

namespace {
constexpr int kPacket = Accelerator::kPacketSize;
// Path stream ids of test rays that are not among the N samples.
constexpr uint64_t kCentrePath = streams::kPath + (uint64_t{1} << 31);
constexpr uint64_t kMotionTestPath = kCentrePath + 1;  // + test index 0..4
}  // namespace

PixelEstimator::PixelEstimator(const Scene& scene, const RenderSettings& settings, uint64_t seed)
    : scene_(scene),
      settings_(settings),
      seed_(seed),
      integrator_(scene, settings),
      sampler_(settings),
      one_ray_per_pixel_(sampler_.samples_per_pixel() == 1 && !IsAdaptive(settings.aa.method) &&
                         !IsAdaptive(settings.motion.method) && !UsesPixelAuto(settings)),
      auto_(UsesPixelAuto(settings)),
      auto_schedule_(kAutoMinSamples, sampler_.samples_per_pixel()) {
  auto_settings_.min_samples = auto_schedule_.first();
  auto_settings_.max_samples = auto_schedule_.max();
  auto_settings_.target_error = settings.target_error;
  auto_settings_.gated_samples = std::min(auto_schedule_.max(), 4 * auto_schedule_.first());
  auto_settings_.variance_exponent =
      VarianceExponentOf(settings.sampler != SampleSequence::kIndependent);
  for (Effect e : {Effect::kAa, Effect::kMotion, Effect::kDof})
    if (settings[e].method != Method::kBaseline) pixel_timer_mask_ |= EffectTimer::Bit(e);
}

void PixelEstimator::CountPixel(PixelCounts& counts, uint32_t camera_rays, bool refined) const {
  counts.rays.camera += camera_rays;
  for (Effect e : {Effect::kAa, Effect::kMotion, Effect::kDof})
    counts.effect(e).AddPoint(camera_rays, refined && (IsAdaptive(settings_[e].method) ||
                                                       settings_[e].method == Method::kAuto));
}

Rgb PixelEstimator::Estimate(int x, int y, PixelCounts& counts) const {
  const EffectTimer timer(pixel_timer_mask_);
  const PixelStreams pixel = sampler_.Streams(PixelStream(seed_, x, y, settings_.sampler));
  switch (settings_.aa.method) {
    case Method::kFum:
    case Method::kTum:
      return CentreTested(x, y, pixel, counts, settings_.aa.method);
    case Method::kSqm:
      return Quadrants(x, y, pixel, counts);
    default:
      break;
  }
  if (settings_.motion.method == Method::kAdaptive) return MotionTested(x, y, pixel, counts);
  const int n = sampler_.samples_per_pixel();
  const Rgb sum = UniformSum(x, y, pixel, 0, n, counts);
  CountPixel(counts, static_cast<uint32_t>(n), false);
  return sum / static_cast<float>(n);
}

void PixelEstimator::Trace(const CameraSample* samples, const uint64_t* path_ids, int count,
                           const PixelStreams& pixel, PixelCounts& counts, Rgb* colours,
                           SurfaceKey* keys) const {
  Ray rays[kPacket];
  HitPacket hits;
  RandomStream paths[kPacket];
  PixelCounts* const lane_counts[kPacket] = {&counts, &counts, &counts, &counts,
                                             &counts, &counts, &counts, &counts};
  static_assert(kPacket == 8);
  for (int j0 = 0; j0 < count; j0 += kPacket) {
    const int n = std::min(kPacket, count - j0);
    scene_.camera().GenerateRays(samples + j0, n, rays);
    scene_.accelerator().IntersectPacket(rays, n, &hits);
    if (keys)
      for (int i = 0; i < n; ++i)
        keys[j0 + i] = hits.found[i] ? SurfaceKey{true, hits.material[i], hits.light[i],
                                                  hits.geometric_normal[i], hits.t[i]}
                                     : SurfaceKey{};
    for (int i = 0; i < n; ++i) paths[i] = integrator_.Branch(pixel.pixel, path_ids[j0 + i]);
    if (n == 1) {  // a lone ray (SQM): the scalar path has no lanes to fill
      const SurfaceHit hit = hits[0];
      colours[j0] =
          integrator_.Shade(rays[0], hits.found[0] ? &hit : nullptr, {}, paths[0], counts);
      continue;
    }
    integrator_.ShadePacket(rays, hits, n, paths, lane_counts, colours + j0);
  }
}

Rgb PixelEstimator::UniformSum(int x, int y, const PixelStreams& pixel, int begin, int end,
                               PixelCounts& counts) const {
  CameraSample samples[kPacket];
  uint64_t ids[kPacket];
  Rgb colours[kPacket];
  Rgb sum(0.0f);
  for (int j0 = begin; j0 < end; j0 += kPacket) {
    const int n = std::min(kPacket, end - j0);
    for (int i = 0; i < n; ++i) {
      samples[i] = sampler_.Sample(x, y, j0 + i, pixel);
      ids[i] = streams::kPath + j0 + i;
    }
    Trace(samples, ids, n, pixel, counts, colours);
    for (int i = 0; i < n; ++i) sum += colours[i];
  }
  return sum;
}

// The pixel as the adaptive methods' domain (adaptive/domain.h): sample j is camera sample
// j of the uniform pattern on path stream kPath + j; the running estimate is their mean.
// FUM and TUM's 4 random test rays are samples 0..3, so a refined pixel continues the
// sequence the uniform method would shoot.
class PixelEstimator::PixelDomain {
 public:
  PixelDomain(const PixelEstimator& estimator, int x, int y, const PixelStreams& pixel,
              PixelCounts& counts)
      : estimator_(estimator), x_(x), y_(y), pixel_(pixel), counts_(counts) {}

  void Draw(int begin, int end) {
    sum_ += estimator_.UniformSum(x_, y_, pixel_, begin, end, counts_);
    drawn_ = end;
  }
  Rgb Estimate() const { return sum_ / static_cast<float>(drawn_); }
  Rgb Sum() const { return sum_; }

  // The centre (on its own path stream) and samples 0..3, as one packet.
  Rgb ProbeCentre() {
    CameraSample samples[5];
    uint64_t ids[5];
    samples[0] = estimator_.sampler_.SampleAt(x_, y_, 0, pixel_, {0.5f, 0.5f});
    ids[0] = kCentrePath;
    for (int j = 0; j < 4; ++j) {
      samples[j + 1] = estimator_.sampler_.Sample(x_, y_, j, pixel_);
      ids[j + 1] = streams::kPath + j;
    }
    Rgb test[5];
    estimator_.Trace(samples, ids, 5, pixel_, counts_, test);
    sum_ = test[1] + test[2] + test[3] + test[4];
    drawn_ = 4;
    return test[0];
  }

  // Samples 0..4 of the pattern at the given shutter times, on the motion test's path
  // streams, as one packet.
  std::array<Rgb, 5> AtTimes(const std::array<float, 5>& times) {
    CameraSample samples[5];
    uint64_t ids[5];
    for (int i = 0; i < 5; ++i) {
      samples[i] = estimator_.sampler_.Sample(x_, y_, i, pixel_);
      samples[i].time = times[i];
      ids[i] = kMotionTestPath + i;
    }
    std::array<Rgb, 5> test;
    estimator_.Trace(samples, ids, 5, pixel_, counts_, test.data());
    return test;
  }

 private:
  const PixelEstimator& estimator_;
  int x_, y_;
  const PixelStreams& pixel_;
  PixelCounts& counts_;
  Rgb sum_{0.0f};
  int drawn_ = 0;
};

Rgb PixelEstimator::CentreTested(int x, int y, const PixelStreams& pixel, PixelCounts& counts,
                                 Method method) const {
  PixelDomain domain(*this, x, y, pixel, counts);
  const EffectSettings& aa = settings_.aa;
  const PixelMethodResult result =
      method == Method::kTum ? Tum(domain, aa.rays, aa.eps) : Fum(domain, aa.rays, aa.eps);
  CountPixel(counts, static_cast<uint32_t>(result.rays), result.refined);
  return result.colour;
}

Rgb PixelEstimator::Quadrants(int x, int y, const PixelStreams& pixel, PixelCounts& counts) const {
  // One camera ray per SQM node; node k's path stream is kPath + k.
  struct QuadrantPixel {
    using Value = Rgb;
    const PixelEstimator& estimator;
    int x, y;
    const PixelStreams& pixel;
    PixelCounts& counts;
    Rgb Sample(uint64_t node, Vec2 point) {
      const CameraSample sample =
          estimator.sampler_.SampleAt(x, y, static_cast<int>(node & 0x3fffffff), pixel, point);
      const uint64_t id = streams::kPath + node;
      Rgb colour;
      estimator.Trace(&sample, &id, 1, pixel, counts, &colour);
      return colour;
    }
    Rgb Colour(const Rgb& v) const { return v; }
    static Rgb Average(const std::array<Rgb, 4>& v) { return (v[0] + v[1] + v[2] + v[3]) * 0.25f; }
  } domain{*this, x, y, pixel, counts};
  const SqmSettings sqm{settings_.aa.sqm_depth, settings_.aa.sqm_reuse, settings_.aa.eps};
  SqmResult result;
  const Rgb colour = Sqm(domain, sqm, pixel.film, &result);
  CountPixel(counts, static_cast<uint32_t>(result.samples), result.refined);
  return colour;
}

Rgb PixelEstimator::MotionTested(int x, int y, const PixelStreams& pixel,
                                 PixelCounts& counts) const {
  PixelDomain domain(*this, x, y, pixel, counts);
  const PixelMethodResult result =
      AdaptiveMotion(domain, sampler_.samples_per_pixel(), settings_.motion.eps);
  CountPixel(counts, static_cast<uint32_t>(result.rays), result.refined);
  return result.colour;
}

// The pixel as the auto method's domain (adaptive/auto_method.h): sample j is camera sample
// j of the joint sequence on path stream kPath + j, as the uniform method's; each one's
// colour goes into the blocked mean and what it hit into the surface gate.
void PixelEstimator::AutoStep(int x, int y, AutoPixel& state) const {
  const EffectTimer timer(pixel_timer_mask_);
  const PixelStreams pixel = sampler_.Streams(PixelStream(seed_, x, y, settings_.sampler));
  struct Domain {
    const PixelEstimator& estimator;
    int x, y;
    const PixelStreams& pixel;
    AutoPixel& state;
    void DrawInto(int begin, int end, BlockedMean& mean) {
      CameraSample samples[kPacket];
      uint64_t ids[kPacket];
      Rgb colours[kPacket];
      SurfaceKey keys[kPacket];
      for (int j0 = begin; j0 < end; j0 += kPacket) {
        const int n = std::min(kPacket, end - j0);
        for (int i = 0; i < n; ++i) {
          samples[i] = estimator.sampler_.Sample(x, y, j0 + i, pixel);
          ids[i] = streams::kPath + j0 + i;
        }
        estimator.Trace(samples, ids, n, pixel, state.counts, colours, keys);
        for (int i = 0; i < n; ++i) {
          mean.Add(colours[i]);
          state.gate.Add(keys[i]);
        }
      }
    }
    bool Gated() const { return state.gate.Differs(); }
  } domain{*this, x, y, pixel, state};
  if (state.point.count() == 0)
    state.point.Start(domain, auto_schedule_, auto_settings_.variance_exponent);
  else
    state.point.Continue(domain, auto_schedule_);
}

PixelCounts PixelEstimator::AutoCounts(const AutoPixel& state) const {
  PixelCounts counts = state.counts;
  CountPixel(counts, static_cast<uint32_t>(state.point.count()),
             state.point.count() > auto_schedule_.first());
  return counts;
}

}  // namespace adaptrace
