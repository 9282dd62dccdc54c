#pragma once
// SampleSequence::kStratified: classic jittered stratification made progressive, so that it
// can be read by index and every power-of-two prefix of a domain's samples is stratified.
//
// 2D: the samples walk a quad tree over [0, 1)^2. The base-4 digits of the index, lowest
// first, pick the child at each level, and every node permutes its 4 children
// pseudo-randomly, as a function of the domain's seed and of the path to the node. So samples
// [0, 4^j) put one point in each cell of the 2^j x 2^j grid (a jittered grid), and samples
// [0, 2 4^j) two in each such cell, one in each half, split along x or along y (chosen per
// level by the seed). Inside the finest cell a sample is uniformly jittered.
// 1D: the same tree in base 2 (a scrambled van der Corput sequence): samples [0, 2^m) put one
// point in each interval of length 2^-m.
//
// How: the nested permutations are Owen scrambling of the index's bits, taken as a fraction
// with bit 0 first (bits 2l and 2l + 1 are level l's digit); the scrambled fraction's bits
// alternate between x and y. The node permutations this gives are 8 of the 24 (children 0
// and 1 of a node always in different halves), enough for the prefixes above; each point is
// uniform over [0, 1)^2, and different seeds give independent sequences.
//
// Unlike Sobol's (0, 2)-sequence, only these square (and 2:1) strata are guaranteed, not
// every elementary interval, and the padded dimensions of one stream (film 0-1, lens 2-3,
// time 4) are independently scrambled sequences rather than dimensions of one net.

#include <adaptrace/samplers/owen_scrambling.h>
#include <adaptrace/util/random.h>

#include <array>
#include <cstdint>

namespace adaptrace {

// The bits at even positions of `v` packed into the low 16 bits, in order (Morton decode).
constexpr uint32_t EvenBits(uint32_t v) {
  v &= 0x55555555u;
  v = (v | (v >> 1)) & 0x33333333u;
  v = (v | (v >> 2)) & 0x0f0f0f0fu;
  v = (v | (v >> 4)) & 0x00ff00ffu;
  v = (v | (v >> 8)) & 0x0000ffffu;
  return v;
}

class StratifiedStream {
 public:
  explicit StratifiedStream(uint64_t key) : key_(key) {}

  // Sample `index` of the 2D domain `dimension` (film 0, lens 2: any number names a domain),
  // as 24-bit fractions.
  Vec2 Get2D(uint32_t index, uint32_t dimension = 0) const {
    const uint64_t seed = Seed(2, dimension);
    // Fraction bits 31, 29, ... are the x bits of levels 0, 1, ...; 30, 28, ... the y bits.
    const uint32_t v = ReverseBits(OwenScrambleReversed(index, seed));
    uint32_t x = EvenBits(v >> 1), y = EvenBits(v);
    // Which axis each level's first bit goes to (bit 15 - l for level l).
    const uint32_t swap = static_cast<uint32_t>((seed * 0xd1b54a32d192ed03ull) >> 48) & (x ^ y);
    x ^= swap, y ^= swap;
    // Below 2^-16 (past 8 levels of digits): independent jitter.
    const uint64_t jitter = MixBits(seed ^ (uint64_t{index} * 0x9e3779b97f4a7c15ull));
    return {static_cast<float>((x << 8) | static_cast<uint32_t>(jitter >> 56)) * 0x1p-24f,
            static_cast<float>((y << 8) | static_cast<uint32_t>((jitter >> 48) & 0xff)) * 0x1p-24f};
  }
  // Sample `index` of the 1D domain `dimension` (time 4).
  float Get1D(uint32_t index, uint32_t dimension = 0) const {
    return BitsToUnit(ReverseBits(OwenScrambleReversed(index, Seed(1, dimension))));
  }

 private:
  // Each domain (its arity and dimension) scrambled by its own seed:
  // HashCombine(key, arity << 32 | dimension), the mix of the tag from a table when small.
  uint64_t Seed(uint64_t arity, uint32_t dimension) const {
    if (dimension < kTabulated) return HashCombineMixed(key_, kMixedTags[arity - 1][dimension]);
    return HashCombine(key_, (arity << 32) | dimension);
  }
  static constexpr uint32_t kTabulated = 16;
  static constexpr std::array<std::array<uint64_t, kTabulated>, 2> kMixedTags = [] {
    std::array<std::array<uint64_t, kTabulated>, 2> mixed{};
    for (uint64_t arity = 1; arity <= 2; ++arity)
      for (uint32_t d = 0; d < kTabulated; ++d) mixed[arity - 1][d] = MixBits((arity << 32) | d);
    return mixed;
  }();
  uint64_t key_;
};

}  // namespace adaptrace
