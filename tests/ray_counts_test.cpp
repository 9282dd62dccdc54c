#include <adaptrace/render/ray_counts.h>
#include <adaptrace/util/random.h>
#include <gtest/gtest.h>

#include "test_support.h"

namespace adaptrace {
namespace {

// Pseudo-random counts: small values and, for the maxima, values with the top bit set
// (an unsigned maximum computed with signed compares would get those wrong).
PixelCounts RandomCounts(const RandomStream& random, int pixel) {
  int field = 0;
  const auto next = [&](uint32_t range) {
    return static_cast<uint32_t>(random.Uniform(pixel, field++) * range);
  };
  PixelCounts counts;
  counts.rays = {next(5), next(300), next(40), next(7)};
  for (BasicEffectCounts<uint32_t>& e : counts.effects) {
    e.points = next(3), e.refined = next(2), e.rays = next(1000);
    e.max_rays_per_point = next(2) ? next(1000) : 0x80000000u + next(1000);
  }
  counts.nonfinite = next(2);
  return counts;
}

using testing::ExpectSameCounts;

TEST(PixelCountsSum, EqualsAddingThePixelsOneByOne) {
  const RandomStream random(17);
  for (int pixels = 0; pixels <= 8; ++pixels) {
    PixelCounts expected;
    PixelCountsSum sum;
    for (int i = 0; i < pixels; ++i) {
      const PixelCounts counts = RandomCounts(random, pixels * 8 + i);
      expected += counts;
      sum.Add(counts);
    }
    ExpectSameCounts(sum.Sum(), expected);
  }
}

TEST(PixelCountsSum, KeepsTheLargestRaysPerPointAboveTwoToThe31) {
  PixelCounts small, large;
  small.effect(Effect::kShadows).max_rays_per_point = 5;
  large.effect(Effect::kShadows).max_rays_per_point = 0xfffffff0u;
  PixelCountsSum sum;
  sum.Add(large);
  sum.Add(small);
  EXPECT_EQ(sum.Sum().effect(Effect::kShadows).max_rays_per_point, 0xfffffff0u);
  EXPECT_EQ(sum.Sum().effect(Effect::kAa).max_rays_per_point, 0u);
}

}  // namespace
}  // namespace adaptrace
