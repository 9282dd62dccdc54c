#pragma once
// The domains the paper's adaptive methods run over, as the methods see them: something
// that draws samples and holds an estimate, and the test samples each method looks at.
// The methods (pixel_methods.h, penumbra_methods.h, adaptive_glossy.h, adaptive_motion.h,
// sqm.h) know no physics and no ray tracer; the renderer supplies the domains (the pixel in
// render/pixel_estimator.cpp, the light in render/direct_lighting.cpp, the glossy lobe in
// render/integrator.cpp), and the tests supply fake ones.
//
// Every sequence domain (all methods but SQM) draws from one fixed pattern of samples:
//   void Draw(int begin, int end)  draws samples [begin, end) into the running estimate
//   Rgb Estimate() const           the running estimate's colour: the mean of the samples
//                                  drawn so far (the light: the radiance of its sums)
// What each method's test needs besides:
//   FUM, TUM (pixel)          Rgb ProbeCentre()  traces the centre and samples [0, 4) at
//                             once; samples 0..3 join the estimate; returns the centre
//                             Rgb Sum() const    the sum of the samples drawn
//   adaptive motion (pixel)   std::array<Rgb, 5> AtTimes(const std::array<float, 5>&)
//                             one sample at each shutter time, outside the estimate
//   FPM, TPM (light)          CornerTest Corners()  the corner rays: how many corners lie
//                             above the point's horizon (tested), how many of those are seen
//                             void AssumeLit(int n)  the estimate of a fully lit light of
//                             n samples, found without shadow rays
//   adaptive glossy (lobe)    std::array<Rgb, 4> Probe()  draws samples [0, 4) and returns
//                             their colours; Rgb Sum() const
//   SQM (any square domain)   using Value = ...;  Value Sample(uint64_t node, Vec2 point);
//                             Rgb Colour(const Value&) const;
//                             static Value Average(const std::array<Value, 4>&)

#include <adaptrace/util/random.h>  // Vec2
#include <adaptrace/util/vecmath.h>

#include <array>
#include <concepts>
#include <cstdint>

namespace adaptrace {

template <class D>
concept SequentialDomain = requires(D& d, const D& c, int i) {
  d.Draw(i, i);
  { c.Estimate() } -> std::convertible_to<Rgb>;
};

template <class D>
concept CentreTestDomain = SequentialDomain<D> && requires(D& d, const D& c) {
  { d.ProbeCentre() } -> std::convertible_to<Rgb>;
  { c.Sum() } -> std::convertible_to<Rgb>;
};

template <class D>
concept ShutterTestDomain = SequentialDomain<D> && requires(D& d, const std::array<float, 5>& t) {
  { d.AtTimes(t) } -> std::same_as<std::array<Rgb, 5>>;
};

// The corner test's outcome.
struct CornerTest {
  int tested = 0;   // corners above the point's horizon, each with one ray
  int visible = 0;  // of those, the unblocked ones
};

template <class D>
concept CornerTestDomain = SequentialDomain<D> && requires(D& d, int n) {
  { d.Corners() } -> std::same_as<CornerTest>;
  d.AssumeLit(n);
};

template <class D>
concept LobeTestDomain = SequentialDomain<D> && requires(D& d, const D& c) {
  { d.Probe() } -> std::same_as<std::array<Rgb, 4>>;
  { c.Sum() } -> std::convertible_to<Rgb>;
};

template <class D>
concept QuadrantDomain = requires(D& d, const D& c, const typename D::Value& v,
                                  const std::array<typename D::Value, 4>& four) {
  { d.Sample(uint64_t{0}, Vec2{}) } -> std::same_as<typename D::Value>;
  { c.Colour(v) } -> std::convertible_to<Rgb>;
  { D::Average(four) } -> std::same_as<typename D::Value>;
};

// What a method did at one point, for the counts.
struct Refinement {
  int samples = 0;       // samples drawn into the estimate (test samples outside it not counted)
  bool refined = false;  // the test asked for more than the test samples
};

}  // namespace adaptrace
