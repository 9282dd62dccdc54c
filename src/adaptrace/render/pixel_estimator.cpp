#include <adaptrace/adaptive/adaptive.h>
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
                         !IsAdaptive(settings.motion.method)) {
  for (Effect e : {Effect::kAa, Effect::kMotion, Effect::kDof})
    if (settings[e].method != Method::kOff) pixel_timer_mask_ |= EffectTimer::Bit(e);
}

void PixelEstimator::CountPixel(PixelCounts& counts, uint32_t camera_rays, bool refined) const {
  counts.rays.camera += camera_rays;
  for (Effect e : {Effect::kAa, Effect::kMotion, Effect::kDof})
    counts.effect(e).AddPoint(camera_rays, refined && IsAdaptive(settings_[e].method));
}

Rgb PixelEstimator::Estimate(int x, int y, PixelCounts& counts) const {
  const EffectTimer timer(pixel_timer_mask_);
  const PixelStreams pixel = sampler_.Streams(PixelStream(seed_, x, y, settings_.sampler));
  switch (settings_.aa.method) {
    case Method::kFum:
      return Fum(x, y, pixel, counts, false);
    case Method::kTum:
      return Fum(x, y, pixel, counts, true);
    case Method::kSqm:
      return Sqm(x, y, pixel, counts);
    default:
      break;
  }
  if (settings_.motion.method == Method::kAdaptive) return AdaptiveMotion(x, y, pixel, counts);
  const int n = sampler_.samples_per_pixel();
  const Rgb sum = UniformSum(x, y, pixel, 0, n, counts);
  CountPixel(counts, static_cast<uint32_t>(n), false);
  return sum / static_cast<float>(n);
}

void PixelEstimator::Trace(const CameraSample* samples, const uint64_t* path_ids, int count,
                           const PixelStreams& pixel, PixelCounts& counts, Rgb* colours) const {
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

// FUM and TUM: the 4 random test rays are samples 0..3 of the uniform pattern, so a
// refined pixel continues the sequence the uniform method would shoot.
Rgb PixelEstimator::Fum(int x, int y, const PixelStreams& pixel, PixelCounts& counts,
                        bool thresholded) const {
  const int max = settings_.aa.rays;
  CameraSample samples[5];
  uint64_t ids[5];
  samples[0] = sampler_.SampleAt(x, y, 0, pixel, {0.5f, 0.5f});
  ids[0] = kCentrePath;
  for (int j = 0; j < 4; ++j) {
    samples[j + 1] = sampler_.Sample(x, y, j, pixel);
    ids[j + 1] = streams::kPath + j;
  }
  Rgb test[5];
  Trace(samples, ids, 5, pixel, counts, test);
  const Rgb& centre = test[0];
  Rgb sum = test[1] + test[2] + test[3] + test[4];
  if (max <= 4 || ColourDifference(sum / 4.0f, centre) <= settings_.aa.eps) {
    CountPixel(counts, 5, false);
    return (centre + sum) / 5.0f;
  }
  int drawn = 4;
  const auto draw = [&](int begin, int end) {
    sum += UniformSum(x, y, pixel, begin, end, counts);
    drawn = end;  // the mean below divides by the samples drawn so far
  };
  if (thresholded) {
    drawn = RefineByDoubling(4, max, settings_.aa.eps, draw,
                             [&] { return sum / static_cast<float>(drawn); });
  } else {
    draw(4, max);
    drawn = max;
  }
  CountPixel(counts, static_cast<uint32_t>(drawn + 1), true);
  return sum / static_cast<float>(drawn);
}

Rgb PixelEstimator::Sqm(int x, int y, const PixelStreams& pixel, PixelCounts& counts) const {
  // One camera ray per SQM node; node k's path stream is kPath + k.
  struct PixelDomain {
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
  const Rgb colour = StratifiedQuadrants<PixelDomain>(domain, sqm, pixel.film).Estimate(&result);
  CountPixel(counts, static_cast<uint32_t>(result.samples), result.refined);
  return colour;
}

Rgb PixelEstimator::AdaptiveMotion(int x, int y, const PixelStreams& pixel,
                                   PixelCounts& counts) const {
  CameraSample samples[5];
  uint64_t ids[5];
  for (int i = 0; i < 5; ++i) {
    samples[i] = sampler_.Sample(x, y, i, pixel);
    samples[i].time = 0.25f * static_cast<float>(i);  // 0, 1/4, 1/2, 3/4, 1 of the shutter
    ids[i] = kMotionTestPath + i;
  }
  Rgb test[5];
  Trace(samples, ids, 5, pixel, counts, test);
  bool differ = false;
  for (int i = 0; i < 5; ++i)
    for (int k = i + 1; k < 5; ++k)
      differ |= ColourDifference(test[i], test[k]) > settings_.motion.eps;
  if (!differ) {
    CountPixel(counts, 5, false);
    return (test[0] + test[1] + test[2] + test[3] + test[4]) / 5.0f;
  }
  const int n = sampler_.samples_per_pixel();
  const Rgb sum = UniformSum(x, y, pixel, 0, n, counts);
  CountPixel(counts, static_cast<uint32_t>(5 + n), true);
  return sum / static_cast<float>(n);
}

}  // namespace adaptrace
