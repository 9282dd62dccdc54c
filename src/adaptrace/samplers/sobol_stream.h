#pragma once
// One Owen-scrambled Sobol sequence for one domain at one point: sample k of the domain is
// point k of the sequence, so a method that doubles its samples (4, 8, 16, ...) consumes
// stratified prefixes. The stream's key (a RandomStream key: pixel, path, domain) seeds the
// scrambling of each of its dimensions independently.

#include <adaptrace/samplers/owen_scrambling.h>
#include <adaptrace/samplers/sobol.h>
#include <adaptrace/util/random.h>

namespace adaptrace {

class SobolStream {
 public:
  explicit SobolStream(uint64_t key) : key_(key) {}

  // Sample `index` of a 1D domain (Sobol dimension 0, the scrambled van der Corput points).
  float Get1D(uint32_t index) const {
    return BitsToUnit(OwenScramble(SobolBits(index, 0), DimensionSeed(0)));
  }
  // Sample `index` of a 2D domain: Sobol dimensions 0 and 1, a (0, 2)-sequence.
  Vec2 Get2D(uint32_t index) const {
    return {BitsToUnit(OwenScramble(SobolBits(index, 0), DimensionSeed(0))),
            BitsToUnit(OwenScramble(SobolBits(index, 1), DimensionSeed(1)))};
  }

 private:
  uint64_t DimensionSeed(uint32_t dimension) const { return HashCombine(key_, dimension); }
  uint64_t key_;
};

}  // namespace adaptrace
