#pragma once
// One Owen-scrambled Sobol sequence for one domain at one point: sample k of the domain is
// point k of the sequence, so a method that doubles its samples (4, 8, 16, ...) consumes
// stratified prefixes. The stream's key (a RandomStream key: pixel, path, domain) seeds the
// scrambling of each of its dimensions independently. RandomStream draws from it under
// SampleSequence::kSobol.

#include <adaptrace/samplers/owen_scrambling.h>
#include <adaptrace/samplers/sobol.h>
#include <adaptrace/util/random.h>

namespace adaptrace {

class SobolStream {
 public:
  explicit SobolStream(uint64_t key) : key_(key) {}

  // Sample `index` of Sobol dimension `dimension` (< kSobolDimensions).
  float Get1D(uint32_t index, uint32_t dimension = 0) const {
    return BitsToUnit(
        OwenScramble(SobolBits(index, static_cast<int>(dimension)), DimensionSeed(dimension)));
  }
  // Sample `index` of dimensions `first` and `first` + 1; 0 and 1 are a (0, 2)-sequence.
  Vec2 Get2D(uint32_t index, uint32_t first = 0) const {
    return {Get1D(index, first), Get1D(index, first + 1)};
  }

 private:
  uint64_t DimensionSeed(uint32_t dimension) const { return HashCombine(key_, dimension); }
  uint64_t key_;
};

}  // namespace adaptrace
