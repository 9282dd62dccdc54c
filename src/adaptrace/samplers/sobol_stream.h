#pragma once
// One Owen-scrambled Sobol sequence for one domain at one point: sample k of the domain is
// point k of the sequence, so a method that doubles its samples (4, 8, 16, ...) consumes
// stratified prefixes. The stream's key (a RandomStream key: pixel, path, domain) seeds the
// scrambling of each of its dimensions independently. RandomStream draws from it under
// SampleSequence::kSobol.

#include <adaptrace/samplers/owen_scrambling.h>
#include <adaptrace/samplers/sobol.h>
#include <adaptrace/util/random.h>

#include <array>

namespace adaptrace {

class SobolStream {
 public:
  explicit SobolStream(uint64_t key) : key_(key) {}

  // Sample `index` of Sobol dimension `dimension` (< kSobolDimensions): the bits of
  // OwenScramble(SobolBits(index, dimension), HashCombine(key, dimension)), computed on the
  // reversed bits throughout (one bit reversal instead of three).
  float Get1D(uint32_t index, uint32_t dimension = 0) const {
    return BitsToUnit(ReverseBits(OwenScrambleReversed(
        SobolBitsReversed(index, static_cast<int>(dimension)), DimensionSeed(dimension))));
  }
  // Sample `index` of dimensions `first` and `first` + 1; 0 and 1 are a (0, 2)-sequence.
  Vec2 Get2D(uint32_t index, uint32_t first = 0) const {
    return {Get1D(index, first), Get1D(index, first + 1)};
  }

 private:
  // HashCombine(key, dimension), with MixBits(dimension) from a table.
  uint64_t DimensionSeed(uint32_t dimension) const {
    return HashCombineMixed(key_, kMixedDimensions[dimension]);
  }
  static constexpr std::array<uint64_t, kSobolDimensions> kMixedDimensions = [] {
    std::array<uint64_t, kSobolDimensions> mixed{};
    for (int d = 0; d < kSobolDimensions; ++d) mixed[d] = MixBits(static_cast<uint64_t>(d));
    return mixed;
  }();
  uint64_t key_;
};

}  // namespace adaptrace
