// The `auto` method against fake domains: where it stops, that it never stops before the
// minimum or goes past the maximum, that its draws continue one sequence, that gates only
// add samples; and the neighbour dilation and surface gate it uses in the pixel domain.

#include <adaptrace/adaptive/auto_method.h>
#include <adaptrace/adaptive/neighbour_dilation.h>
#include <adaptrace/adaptive/surface_gate.h>
#include <adaptrace/util/random.h>
#include <gtest/gtest.h>

#include <functional>
#include <utility>
#include <vector>

namespace adaptrace {
namespace {

// Sample k has colour value(k); the draws are recorded.
struct FakeDomain {
  std::function<Rgb(int)> value;
  bool gated = false;
  std::vector<std::pair<int, int>> draws;

  void DrawInto(int begin, int end, BlockedMean& mean) {
    draws.emplace_back(begin, end);
    for (int k = begin; k < end; ++k) mean.Add(value(k));
  }
  bool Gated() const { return gated; }
};
static_assert(AutoDomain<FakeDomain>);

FakeDomain Valued(std::function<Rgb(int)> value, bool gated = false) {
  FakeDomain domain;
  domain.value = std::move(value);
  domain.gated = gated;
  return domain;
}

FakeDomain Noisy(uint64_t seed, float level = 0.5f, float spread = 0.5f) {
  const RandomStream random(seed);
  return Valued([=](int k) { return Rgb(level + spread * (random.Uniform(k) - 0.5f)); });
}

AutoSettings Settings(float target, int max = 256) {
  AutoSettings s;
  s.min_samples = 16;
  s.max_samples = max;
  s.target_error = target;
  s.gated_samples = 64;
  return s;
}

TEST(Auto, FlatPointStopsAtTheMinimum) {
  FakeDomain domain = Valued([](int) { return Rgb(0.3f); });
  const AutoResult r = Auto(domain, Settings(1e-6f));
  EXPECT_EQ(r.samples, 16);
  EXPECT_FALSE(r.refined);
  EXPECT_FLOAT_EQ(r.colour.x, 0.3f);
  EXPECT_EQ(r.error, 0.0f);
}

TEST(Auto, NeverStopsBeforeTheMinimum) {
  // Any target, even one every estimate meets, draws the forced minimum first.
  for (float target : {1e9f, 1.0f, 0.0f}) {
    FakeDomain domain = Noisy(3);
    const AutoResult r = Auto(domain, Settings(target));
    EXPECT_GE(r.samples, 16) << target;
    ASSERT_FALSE(domain.draws.empty());
    EXPECT_EQ(domain.draws.front(), std::make_pair(0, 16));
  }
}

TEST(Auto, StopsAtTheFirstCheckWhoseEstimateMeetsTheTarget) {
  // Replays the checks by hand: the count is the first of 16, 32, ... whose prefix's
  // blocked estimate is at most the target.
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    const float target = 2e-4f;
    FakeDomain domain = Noisy(seed);
    const AutoResult r = Auto(domain, Settings(target));
    int expected = 256;
    BlockedMean mean;
    for (int c = 16, k = 0; c <= 256; c *= 2) {
      mean.Grow(c);
      for (; k < c; ++k) mean.Add(domain.value(k));
      if (EstimatedRelativeError(mean) <= target) {
        expected = c;
        break;
      }
    }
    EXPECT_EQ(r.samples, expected) << seed;
    EXPECT_FLOAT_EQ(r.error, EstimatedRelativeError(mean)) << seed;
  }
}

TEST(Auto, DrawsContinueOnePrefixAndStopAtTheMaximum) {
  FakeDomain domain = Noisy(9);
  const AutoResult r = Auto(domain, Settings(0.0f, 200));  // target 0: only the maximum stops
  EXPECT_EQ(r.samples, 200);
  EXPECT_TRUE(r.refined);
  const std::vector<std::pair<int, int>> expected = {
      {0, 16}, {16, 32}, {32, 64}, {64, 128}, {128, 200}};
  EXPECT_EQ(domain.draws, expected);
}

TEST(Auto, SmallerTargetsNeverTakeFewerSamples) {
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    int previous = 0;
    for (float target : {1e-2f, 1e-3f, 1e-4f, 1e-5f, 1e-6f}) {
      FakeDomain domain = Noisy(seed);
      const int samples = Auto(domain, Settings(target)).samples;
      EXPECT_GE(samples, previous) << seed << " " << target;
      previous = samples;
    }
  }
}

TEST(Auto, GatesOnlyAddSamples) {
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    for (float target : {1e-2f, 1e-3f, 1e-4f}) {
      FakeDomain open = Noisy(seed), shut = Noisy(seed);
      open.gated = true;
      const AutoResult gated = Auto(open, Settings(target));
      const AutoResult free = Auto(shut, Settings(target));
      EXPECT_GE(gated.samples, free.samples) << seed;
      EXPECT_GE(gated.samples, 64) << seed;
      // Past the floor the statistics decide as before: the gated point stops at the floor
      // or where the free one stopped, whichever is later.
      EXPECT_EQ(gated.samples, std::max(64, free.samples)) << seed;
    }
  }
  FakeDomain flat = Valued([](int) { return Rgb(1.0f); }, true);
  EXPECT_EQ(Auto(flat, Settings(1.0f)).samples, 64);  // the floor
  FakeDomain small = Valued([](int) { return Rgb(1.0f); }, true);
  EXPECT_EQ(Auto(small, Settings(1.0f, 32)).samples, 32);  // never past the maximum
}

TEST(Auto, WantsMoreOnlyBelowTheMaximum) {
  const AutoSettings s = Settings(1e-4f, 128);
  EXPECT_TRUE(AutoWantsMore(16, 2e-4f, false, s));
  EXPECT_FALSE(AutoWantsMore(16, 1e-4f, false, s));  // at the target: done
  EXPECT_TRUE(AutoWantsMore(32, 0.0f, true, s));
  EXPECT_FALSE(AutoWantsMore(64, 0.0f, true, s));
  EXPECT_FALSE(AutoWantsMore(128, 1.0f, true, s));
}

TEST(Auto, ErrorIsRelativeToTheMean) {
  // The same relative noise on a bright and a dim point: the dim one's estimate is
  // smaller only through the + 0.01 of the metric.
  FakeDomain bright = Noisy(5, 10.0f, 10.0f), dim = Noisy(5, 1.0f, 1.0f);
  const AutoSettings s = Settings(1.0f);
  const float e_bright = Auto(bright, s).error, e_dim = Auto(dim, s).error;
  EXPECT_NEAR(e_bright / e_dim, (1.0f + 0.01f) / (1.0f + 0.0001f), 0.02f);
}

TEST(NeighbourDilation, SpreadsOnePixelInEightDirections) {
  std::vector<uint8_t> asks(5 * 4, 0);
  asks[1 * 5 + 2] = 1;  // (2, 1)
  asks[3 * 5 + 4] = 1;  // (4, 3), a corner
  const std::vector<uint8_t> out = DilateOverNeighbours(5, 4, asks);
  const std::vector<uint8_t> expected = {0, 1, 1, 1, 0,  //
                                         0, 1, 1, 1, 0,  //
                                         0, 1, 1, 2, 2,  //
                                         0, 0, 0, 2, 2};
  for (size_t i = 0; i < out.size(); ++i) EXPECT_EQ(out[i], expected[i] ? 1 : 0) << i;
}

TEST(NeighbourDilation, AnyNeighbourSkipsThePixelItself) {
  int calls = 0;
  EXPECT_FALSE(AnyNeighbour(3, 3, 1, 1, [&](size_t a, size_t b) {
    ++calls;
    return a == b;
  }));
  EXPECT_EQ(calls, 8);
  calls = 0;
  AnyNeighbour(3, 3, 0, 0, [&](size_t, size_t) { return ++calls, false; });
  EXPECT_EQ(calls, 3);
}

TEST(SurfaceGate, SameSurfaceByWhatWasHit) {
  const SurfaceKey floor{true, 2, -1, {0, 1, 0}, 10.0f};
  SurfaceKey other = floor;
  EXPECT_TRUE(SameSurface(floor, other));
  other.distance = 12.0f;
  EXPECT_TRUE(SameSurface(floor, other));  // a receding floor
  other.distance = 13.0f;
  EXPECT_FALSE(SameSurface(floor, other));  // something in front
  other = floor;
  other.material = 3;
  EXPECT_FALSE(SameSurface(floor, other));
  other = floor;
  other.normal = Normalize(Vec3(0, 1, 1));  // 45 degrees
  EXPECT_FALSE(SameSurface(floor, other));
  other = floor;
  other.light = 0;
  EXPECT_FALSE(SameSurface(floor, other));
  EXPECT_FALSE(SameSurface(floor, SurfaceKey{}));
  EXPECT_TRUE(SameSurface(SurfaceKey{}, SurfaceKey{}));  // background both
}

TEST(SurfaceGate, DiffersOnceAnySampleSawAnotherSurface) {
  SurfaceGate gate;
  EXPECT_TRUE(gate.Empty());
  const SurfaceKey floor{true, 2, -1, {0, 1, 0}, 10.0f};
  gate.Add(floor);
  gate.Add(floor);
  EXPECT_FALSE(gate.Differs());
  gate.Add(SurfaceKey{});
  EXPECT_TRUE(gate.Differs());
  gate.Add(floor);
  EXPECT_TRUE(gate.Differs());
}

}  // namespace
}  // namespace adaptrace
