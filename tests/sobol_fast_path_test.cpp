// The Sobol sampler's fast path (nibble tables of reversed columns, the scramble on reversed
// bits, the dimension's mix from a table) gives the same bits as the plain definition:
// OwenScramble(SobolBits(index, dimension), HashCombine(key, dimension)).

#include <adaptrace/samplers/owen_scrambling.h>
#include <adaptrace/samplers/sobol.h>
#include <adaptrace/samplers/sobol_stream.h>
#include <gtest/gtest.h>

#include <cstdint>

namespace adaptrace {
namespace {

TEST(SobolFastPath, ReversedBitsFromTablesMatchTheColumnLoop) {
  for (int d = 0; d < kSobolDimensions; ++d) {
    for (uint32_t i = 0; i < (1u << 16); ++i)
      ASSERT_EQ(SobolBitsReversed(i, d), ReverseBits(SobolBits(i, d))) << i << ", " << d;
    for (uint64_t k = 0; k < 10000; ++k) {  // indices with high bits too
      const uint32_t i = static_cast<uint32_t>(MixBits(k));
      ASSERT_EQ(SobolBitsReversed(i, d), ReverseBits(SobolBits(i, d))) << i << ", " << d;
    }
  }
}

TEST(SobolFastPath, StreamSamplesAreThePlainDefinition) {
  for (uint64_t key : {0ull, 1ull, 0xdeadbeefull, ~0ull}) {
    const SobolStream stream(key);
    for (uint32_t d = 0; d < static_cast<uint32_t>(kSobolDimensions); ++d) {
      for (uint32_t i : {0u, 1u, 2u, 3u, 100u, 4095u, 65536u, 0xffffffffu}) {
        const float plain =
            BitsToUnit(OwenScramble(SobolBits(i, static_cast<int>(d)), HashCombine(key, d)));
        ASSERT_EQ(stream.Get1D(i, d), plain) << key << ", " << d << ", " << i;
      }
    }
  }
}

}  // namespace
}  // namespace adaptrace
