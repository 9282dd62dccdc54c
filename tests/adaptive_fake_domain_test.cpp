// Each of the paper's methods in adaptive/ (Fum, Tum, Sqm, Fpm, Tpm, AdaptiveGlossy,
// AdaptiveMotion) against fake domains, no scene: what the method asks of its domain, in
// order (the test samples, each Draw's range), the sample counts and the estimate. A
// constant domain stops at the test samples; a domain whose test disagrees refines by the
// method's rule (full N, doubling 4, 8, 16, ... until the mean moves by < eps).

#include <adaptrace/adaptive/adaptive.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace adaptrace {
namespace {

// A sequence domain of every kind (domain.h) whose sample k has the colour value(k). It logs
// what the method asks of it: "centre", "times", "corners", "probe", "lit N", "draw B E".
class FakeDomain {
 public:
  explicit FakeDomain(std::function<Rgb(int)> value) : value_(std::move(value)) {}

  Rgb centre{0.0f};                   // ProbeCentre's centre sample
  std::function<Rgb(float)> at_time;  // AtTimes' colour at a shutter time
  CornerTest corners;                 // what Corners() finds
  std::vector<std::string> log;

  void Draw(int begin, int end) {
    log.push_back(fmt::format("draw {} {}", begin, end));
    Add(begin, end);
  }
  Rgb Estimate() const { return sum_ / static_cast<float>(drawn_); }
  Rgb Sum() const { return sum_; }
  int drawn() const { return drawn_; }

  Rgb ProbeCentre() {
    log.push_back("centre");
    Add(0, 4);
    return centre;
  }
  std::array<Rgb, 5> AtTimes(const std::array<float, 5>& times) {
    log.push_back("times");
    times_ = times;
    std::array<Rgb, 5> colours;
    for (int i = 0; i < 5; ++i) colours[i] = at_time(times[i]);
    return colours;
  }
  CornerTest Corners() {
    log.push_back("corners");
    return corners;
  }
  void AssumeLit(int n) { log.push_back(fmt::format("lit {}", n)); }
  std::array<Rgb, 4> Probe() {
    log.push_back("probe");
    Add(0, 4);
    return {value_(0), value_(1), value_(2), value_(3)};
  }
  const std::array<float, 5>& times() const { return times_; }

 private:
  void Add(int begin, int end) {
    EXPECT_EQ(begin, drawn_) << "draws continue the sequence";
    for (int k = begin; k < end; ++k) sum_ += value_(k);
    drawn_ = end;
  }
  std::function<Rgb(int)> value_;
  Rgb sum_{0.0f};
  int drawn_ = 0;
  std::array<float, 5> times_{};
};

static_assert(CentreTestDomain<FakeDomain>);
static_assert(ShutterTestDomain<FakeDomain>);
static_assert(CornerTestDomain<FakeDomain>);
static_assert(LobeTestDomain<FakeDomain>);

using Log = std::vector<std::string>;

const Rgb kGrey{0.25f, 0.5f, 0.75f};
Rgb Constant(int) { return kGrey; }
// Samples 0..3 have green 1, the rest 0: the mean after n samples is 4 / n in green, so the
// doubling to n moves it by exactly 4 / n (0.5, 0.25, 0.125, ...).
Rgb FourThenZeros(int k) { return {0.5f, k < 4 ? 1.0f : 0.0f, 0.25f}; }

// The draws of doubling from 4 up to `last` (which may be cut at the maximum).
Log Doublings(int last, int max) {
  Log log;
  for (int n = 4; n < last; n = std::min(2 * n, max))
    log.push_back(fmt::format("draw {} {}", n, std::min(2 * n, max)));
  return log;
}
Log Concat(Log a, const Log& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// ----------------------------------------------------------------------------------------
// FUM and TUM.

enum class PixelMethod { kFum, kTum };
PixelMethodResult RunMethod(PixelMethod method, FakeDomain& d, int n, float eps) {
  return method == PixelMethod::kFum ? Fum(d, n, eps) : Tum(d, n, eps);
}

class CentreTest : public ::testing::TestWithParam<PixelMethod> {};

TEST_P(CentreTest, FlatPixelStopsAtTheFiveTestSamplesAndIsTheirMean) {
  FakeDomain d(Constant);
  d.centre = kGrey;
  const PixelMethodResult r = RunMethod(GetParam(), d, 64, 0.0f);
  EXPECT_EQ(d.log, Log{"centre"});
  EXPECT_EQ(r.rays, 5);
  EXPECT_FALSE(r.refined);
  EXPECT_EQ(r.colour, (kGrey + kGrey * 4.0f) / 5.0f);
}

TEST_P(CentreTest, CentreWithinEpsOfTheMeanIsFlatAndTheTestSamplesAreAveragedWithIt) {
  FakeDomain d(Constant);
  d.centre = kGrey + Rgb(0.0f, 0.125f, 0.0f);  // differs by 0.125 in green only
  const PixelMethodResult flat = RunMethod(GetParam(), d, 64, 0.125f);  // <= eps: flat
  EXPECT_EQ(d.log, Log{"centre"});
  EXPECT_FALSE(flat.refined);
  EXPECT_EQ(flat.colour, (d.centre + kGrey * 4.0f) / 5.0f);
  FakeDomain e(Constant);
  e.centre = d.centre;
  EXPECT_TRUE(RunMethod(GetParam(), e, 64, 0.12f).refined);
}

TEST_P(CentreTest, AtMostFourSamplesNeverRefine) {
  for (int n : {1, 4}) {
    FakeDomain d(Constant);
    d.centre = Rgb(1.0f);
    const PixelMethodResult r = RunMethod(GetParam(), d, n, 0.0f);
    EXPECT_EQ(d.log, Log{"centre"}) << n;
    EXPECT_EQ(r.rays, 5);
    EXPECT_FALSE(r.refined);
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, CentreTest,
                         ::testing::Values(PixelMethod::kFum, PixelMethod::kTum),
                         [](const auto& info) {
                           return std::string(info.param == PixelMethod::kFum ? "Fum" : "Tum");
                         });

TEST(Fum, RefinedPixelDrawsTheRestOfTheNSamplesAndLeavesTheCentreOut) {
  for (int n : {5, 16, 100}) {
    FakeDomain d(FourThenZeros);
    d.centre = Rgb(0.0f);
    const PixelMethodResult r = Fum(d, n, 0.05f);
    EXPECT_EQ(d.log, (Log{"centre", fmt::format("draw 4 {}", n)}));
    EXPECT_EQ(r.rays, n + 1);
    EXPECT_TRUE(r.refined);
    EXPECT_FLOAT_EQ(r.colour.y, 4.0f / static_cast<float>(n));
    EXPECT_EQ(r.colour.x, 0.5f);
  }
}

struct TumCase {
  int n;
  float eps;
  int drawn;  // samples at the stop
};

class TumDoubling : public ::testing::TestWithParam<TumCase> {};

TEST_P(TumDoubling, Doubles4816AndStopsWhenTheMeanMovesLessThanEps) {
  const auto [n, eps, drawn] = GetParam();
  FakeDomain d(FourThenZeros);
  d.centre = Rgb(0.0f);
  const PixelMethodResult r = Tum(d, n, eps);
  EXPECT_EQ(d.log, Concat({"centre"}, Doublings(drawn, n)));
  EXPECT_EQ(d.drawn(), drawn);
  EXPECT_EQ(r.rays, drawn + 1);
  EXPECT_TRUE(r.refined);
  EXPECT_FLOAT_EQ(r.colour.y, 4.0f / static_cast<float>(drawn));
}

INSTANTIATE_TEST_SUITE_P(Cases, TumDoubling,
                         ::testing::Values(TumCase{256, 0.9f, 8},    // moves 0.5 < 0.9
                                           TumCase{256, 0.3f, 16},   // 0.25 < 0.3
                                           TumCase{256, 0.2f, 32},   // 0.125 < 0.2
                                           TumCase{256, 0.0f, 256},  // eps 0: all N
                                           TumCase{100, 0.0f, 100},  // 64 -> 100
                                           TumCase{5, 0.0f, 5}),     // 4 -> 5
                         [](const auto& info) {
                           return fmt::format("N{}Eps{}", info.param.n,
                                              static_cast<int>(info.param.eps * 100));
                         });

// ----------------------------------------------------------------------------------------
// Adaptive motion.

TEST(AdaptiveMotion, TestsTheFiveShutterTimesAndAStaticPixelIsTheirMean) {
  FakeDomain d(Constant);
  d.at_time = [](float) { return kGrey; };
  const PixelMethodResult r = AdaptiveMotion(d, 16, 0.0f);
  EXPECT_EQ(d.log, Log{"times"});
  EXPECT_EQ(d.times(), (std::array<float, 5>{0.0f, 0.25f, 0.5f, 0.75f, 1.0f}));
  EXPECT_EQ(r.rays, 5);
  EXPECT_FALSE(r.refined);
  EXPECT_EQ(r.colour, (kGrey + kGrey + kGrey + kGrey + kGrey) / 5.0f);
}

TEST(AdaptiveMotion, AnyTwoTimesThatDifferDrawTheFullNSamplesOutsideTheTest) {
  for (float differing : {0.0f, 0.5f, 1.0f}) {
    FakeDomain d(FourThenZeros);
    d.at_time = [&](float t) { return t == differing ? Rgb(1.0f) : Rgb(0.0f); };
    const PixelMethodResult r = AdaptiveMotion(d, 16, 0.05f);
    EXPECT_EQ(d.log, (Log{"times", "draw 0 16"})) << differing;
    EXPECT_EQ(r.rays, 5 + 16);
    EXPECT_TRUE(r.refined);
    EXPECT_FLOAT_EQ(r.colour.y, 4.0f / 16.0f) << "the mean of the N samples, not of the test";
  }
}

// The test compares every pair, not each time with the mean: a ramp whose ends differ by
// 0.4 refines at eps 0.3 although no time is more than 0.2 from the mean.
TEST(AdaptiveMotion, ComparesEveryPairOfTimes) {
  FakeDomain d(Constant);
  d.at_time = [](float t) { return Rgb(0.4f * t); };
  EXPECT_TRUE(AdaptiveMotion(d, 8, 0.3f).refined);
  FakeDomain e(Constant);
  e.at_time = d.at_time;
  EXPECT_FALSE(AdaptiveMotion(e, 8, 0.4f).refined) << "0.4 is not > 0.4";
}

// ----------------------------------------------------------------------------------------
// FPM and TPM.

struct CornerCase {
  std::string name;
  CornerTest corners;
  PenumbraRegion region;
};
void PrintTo(const CornerCase& c, std::ostream* os) { *os << c.name; }

enum class LightMethod { kFpm, kTpm };
PenumbraResult RunMethod(LightMethod method, FakeDomain& d, int n, float eps) {
  return method == LightMethod::kFpm ? Fpm(d, n) : Tpm(d, n, eps);
}

class CornerTestCase : public ::testing::TestWithParam<std::tuple<LightMethod, CornerCase>> {};

TEST_P(CornerTestCase, LitAssumesTheSamplesUmbraTakesNonePenumbraDrawsThem) {
  const auto& [method, c] = GetParam();
  constexpr int kN = 64;
  FakeDomain d(FourThenZeros);
  d.corners = c.corners;
  const PenumbraResult r = RunMethod(method, d, kN, 0.2f);
  EXPECT_EQ(r.region, c.region);
  EXPECT_EQ(r.refined(), c.region == PenumbraRegion::kPenumbra);
  switch (c.region) {
    case PenumbraRegion::kLit:
      EXPECT_EQ(d.log, (Log{"corners", "lit 64"}));
      EXPECT_EQ(r.samples, 0);
      break;
    case PenumbraRegion::kUmbra:
      EXPECT_EQ(d.log, Log{"corners"});
      EXPECT_EQ(r.samples, 0);
      break;
    case PenumbraRegion::kPenumbra:
      if (method == LightMethod::kFpm) {
        EXPECT_EQ(d.log, (Log{"corners", "draw 0 64"}));
        EXPECT_EQ(r.samples, kN);
      } else {  // 4 first, then doubling: moves 0.5, 0.25, 0.125 < 0.2 at 32 of 64
        EXPECT_EQ(d.log, Concat({"corners", "draw 0 4"}, Doublings(32, kN)));
        EXPECT_EQ(r.samples, 32);
      }
      EXPECT_EQ(d.drawn(), r.samples);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CornerTestCase,
    ::testing::Combine(
        ::testing::Values(LightMethod::kFpm, LightMethod::kTpm),
        ::testing::Values(CornerCase{"AllSeen", {4, 4}, PenumbraRegion::kLit},
                          CornerCase{"AllSeenAboveTheHorizon", {2, 2}, PenumbraRegion::kLit},
                          CornerCase{"NoneSeen", {4, 0}, PenumbraRegion::kUmbra},
                          CornerCase{"NoneSeenAboveTheHorizon", {3, 0}, PenumbraRegion::kUmbra},
                          CornerCase{"SomeSeen", {4, 2}, PenumbraRegion::kPenumbra},
                          CornerCase{"AllButOneSeen", {4, 3}, PenumbraRegion::kPenumbra},
                          // No corner above the horizon: the test cannot decide.
                          CornerCase{"NoneTested", {0, 0}, PenumbraRegion::kPenumbra})),
    [](const auto& info) {
      return fmt::format("{}{}", std::get<0>(info.param) == LightMethod::kFpm ? "Fpm" : "Tpm",
                         std::get<1>(info.param).name);
    });

TEST(Tpm, FewerThanFourSamplesAreDrawnAtOnceAndEpsZeroTakesAllN) {
  FakeDomain few(FourThenZeros);
  few.corners = {4, 1};
  EXPECT_EQ(Tpm(few, 3, 0.0f).samples, 3);
  EXPECT_EQ(few.log, (Log{"corners", "draw 0 3"}));
  FakeDomain all(Constant);
  all.corners = {4, 1};
  EXPECT_EQ(Tpm(all, 100, 0.0f).samples, 100) << "a change of 0 is not < 0";
  EXPECT_EQ(all.log, Concat({"corners", "draw 0 4"}, Doublings(100, 100)));
  FakeDomain settles(Constant);
  settles.corners = {4, 1};
  EXPECT_EQ(Tpm(settles, 100, 0.01f).samples, 8) << "a constant mean settles at once";
}

// ----------------------------------------------------------------------------------------
// Adaptive glossy.

TEST(AdaptiveGlossy, SmoothLobeStopsAtTheFourTestSamples) {
  FakeDomain d(Constant);
  const Refinement r = AdaptiveGlossy(d, 64, 0.0f);
  EXPECT_EQ(d.log, Log{"probe"});
  EXPECT_EQ(r.samples, 4);
  EXPECT_FALSE(r.refined);
  EXPECT_EQ(d.Estimate(), kGrey);
}

TEST(AdaptiveGlossy, TestSamplesThatDifferFromTheirMeanRefineByDoubling) {
  // Samples 0..3: one of them bright, so it differs from the mean by 3/4.
  const auto one_bright = [](int k) { return Rgb(k == 2 ? 1.0f : 0.0f); };
  for (const auto& [eps, drawn] : {std::pair{0.0f, 64}, std::pair{0.1f, 16}}) {
    FakeDomain d(one_bright);
    const Refinement r = AdaptiveGlossy(d, 64, eps);
    EXPECT_EQ(d.log, Concat({"probe"}, Doublings(drawn, 64))) << eps;
    EXPECT_EQ(r.samples, drawn);
    EXPECT_TRUE(r.refined);
    EXPECT_FLOAT_EQ(d.Estimate().x, 1.0f / static_cast<float>(drawn));
  }
  FakeDomain d(one_bright);
  EXPECT_FALSE(AdaptiveGlossy(d, 64, 0.75f).refined) << "3/4 is not > 3/4";
}

TEST(AdaptiveGlossy, AtMostFourSamplesAreAllDrawnWithoutTheTest) {
  for (int n : {1, 3, 4}) {
    FakeDomain d(FourThenZeros);
    const Refinement r = AdaptiveGlossy(d, n, 0.0f);
    EXPECT_EQ(d.log, Log{fmt::format("draw 0 {}", n)});
    EXPECT_EQ(r.samples, n);
    EXPECT_FALSE(r.refined);
  }
}

// ----------------------------------------------------------------------------------------
// SQM through its named entry point (the recursion itself: adaptive_refinement_test.cpp).

struct SquareDomain {
  using Value = Rgb;
  std::function<Rgb(Vec2)> colour;
  int samples = 0;
  Rgb Sample(uint64_t, Vec2 p) {
    ++samples;
    return colour(p);
  }
  Rgb Colour(const Rgb& v) const { return v; }
  static Rgb Average(const std::array<Rgb, 4>& v) { return (v[0] + v[1] + v[2] + v[3]) * 0.25f; }
};
static_assert(QuadrantDomain<SquareDomain>);

TEST(Sqm, ConstantDomainStopsAtFourAndAnEdgeThroughTheMiddleSplitsOnce) {
  SquareDomain flat{[](Vec2) { return kGrey; }};
  SqmResult result;
  EXPECT_EQ(Sqm(flat, {3, false, 0.0f}, RandomStream(1), &result), kGrey);
  EXPECT_EQ(result.samples, 4);
  EXPECT_EQ(flat.samples, 4);
  EXPECT_FALSE(result.refined);
  // x >= 1/2 bright: every quadrant differs from the mean 1/2 by 1/2; its children agree.
  for (bool reuse : {false, true}) {
    SquareDomain edge{[](Vec2 p) { return Rgb(p.x >= 0.5f ? 1.0f : 0.0f); }};
    SqmResult split;
    EXPECT_EQ(Sqm(edge, {3, reuse, 0.25f}, RandomStream(2), &split).x, 0.5f);
    EXPECT_EQ(split.samples, reuse ? 4 + 4 * 3 : 4 + 16);
    EXPECT_EQ(edge.samples, split.samples);
    EXPECT_TRUE(split.refined);
  }
}

// ----------------------------------------------------------------------------------------
// adaptive/ knows no physics and no ray tracer: its headers include only each other, util/
// and the standard library.

TEST(AdaptiveFolder, IncludesNothingFromTheRendererTheAcceleratorThePacketsOrEmbree) {
  namespace fs = std::filesystem;
  const fs::path folder =
      fs::path(ADAPTRACE_TEST_DATA).parent_path().parent_path() / "src" / "adaptrace" / "adaptive";
  int files = 0;
  for (const auto& entry : fs::directory_iterator(folder)) {
    ++files;
    std::ifstream in(entry.path());
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
      if (line.rfind("#include", 0) != 0) continue;
      const bool allowed = line.find("<adaptrace/adaptive/") != std::string::npos ||
                           line.find("<adaptrace/util/") != std::string::npos ||
                           line.find("<adaptrace/") == std::string::npos;
      EXPECT_TRUE(allowed) << entry.path().filename().string() << ":" << number << ": " << line;
      EXPECT_EQ(line.find("embree"), std::string::npos)
          << entry.path().filename().string() << ":" << number << ": " << line;
    }
  }
  EXPECT_GE(files, 8) << folder;
}

}  // namespace
}  // namespace adaptrace
