#pragma once
// Counter-based random numbers: a value is a pure function of (stream key, sample index,
// dimension), so images do not depend on thread count or tile order, and adaptive
// refinement continues a point's samples deterministically (sample 4, 5, ... after the
// 4 test samples).

#include <cstdint>

namespace adaptrace {

// SplitMix64 finaliser: a bijective 64-bit mixer with full avalanche.
constexpr uint64_t MixBits(uint64_t v) {
  v ^= v >> 30;
  v *= 0xbf58476d1ce4e5b9ULL;
  v ^= v >> 27;
  v *= 0x94d049bb133111ebULL;
  v ^= v >> 31;
  return v;
}

// HashCombine(seed, value) given MixBits(value): for values whose mix is tabulated.
constexpr uint64_t HashCombineMixed(uint64_t seed, uint64_t mixed_value) {
  return MixBits(seed ^ (mixed_value + 0x9e3779b97f4a7c15ULL + (seed << 6) + (seed >> 2)));
}

constexpr uint64_t HashCombine(uint64_t seed, uint64_t value) {
  return HashCombineMixed(seed, MixBits(value));
}

struct Vec2 {
  float x = 0, y = 0;
};

// Where a stream's samples come from (RenderSettings::sampler):
//   kIndependent  each sample a hash of (stream, index, dimension): independent numbers
//   kStratified   jittered stratification by index: sample k of a 2D domain lies in a cell of
//                 a randomly permuted quad tree, so every prefix of 4^j samples is a jittered
//                 2^j x 2^j grid (2 4^j: two per cell, one in each half); 1D domains the same
//                 in base 2; each domain (stream and dimension) permuted independently
//   kSobol        sample k of the stream is point k of an Owen-scrambled Sobol sequence that
//                 the stream's key scrambles: every power-of-two prefix is stratified, and
//                 different streams (points, domains) are independently scrambled
enum class SampleSequence : uint8_t { kIndependent, kSobol, kStratified };

// The Owen-scrambled Sobol sequence behind SampleSequence::kSobol (samplers/sobol_stream.cpp):
// sample `index` of Sobol dimension `dimension` (and the next one), scrambled by `key`.
float SobolSample1D(uint64_t key, uint64_t index, uint32_t dimension);
Vec2 SobolSample2D(uint64_t key, uint64_t index, uint32_t dimension);
// The same for SampleSequence::kStratified (samplers/stratified_stream.cpp): sample `index` of
// the 1D or 2D domain `dimension`, permuted by `key`.
float StratifiedSample1D(uint64_t key, uint64_t index, uint32_t dimension);
Vec2 StratifiedSample2D(uint64_t key, uint64_t index, uint32_t dimension);

// One domain's stream of uniform samples in [0, 1), addressed by sample index and dimension:
// the light samples of one shading point, the lobe samples of one glossy point, the film
// positions of one pixel. Derived streams (Child) take their parent's sequence.
class RandomStream {
 public:
  constexpr explicit RandomStream(uint64_t key,
                                  SampleSequence sequence = SampleSequence::kIndependent)
      : key_(MixBits(key)), sequence_(sequence) {}
  constexpr RandomStream() = default;  // for arrays filled before use

  // A derived, statistically independent stream, e.g. for one shading point's shadow rays.
  constexpr RandomStream Child(uint64_t tag) const {
    return RandomStream(HashCombine(key_, tag), sequence_);
  }
  // The same stream drawing from Sobol dimensions `first`, first + 1, ...: the domains of one
  // point that are sampled together (a pixel's film position, lens and time) take distinct
  // dimensions of one sequence, so they are stratified jointly. Stratified streams take
  // independently permuted sequences for distinct dimensions. No effect on independent
  // streams.
  constexpr RandomStream WithDimensions(uint32_t first) const {
    RandomStream stream = *this;
    stream.first_dimension_ = first;
    return stream;
  }

  float Uniform(uint64_t sample_index, uint32_t dimension = 0) const {
    if (sequence_ == SampleSequence::kSobol)
      return SobolSample1D(key_, sample_index, first_dimension_ + dimension);
    if (sequence_ == SampleSequence::kStratified)
      return StratifiedSample1D(key_, sample_index, first_dimension_ + dimension);
    return ToUnit(HashCombine(HashCombine(key_, sample_index), dimension));
  }
  // Two numbers for one sample. Independent: from a single 64-bit hash, its top two 24-bit
  // fields (half the hashing of two Uniform calls; each shadow, lens and film sample draws
  // one).
  Vec2 Uniform2D(uint64_t sample_index, uint32_t first_dimension = 0) const {
    if (sequence_ == SampleSequence::kSobol)
      return SobolSample2D(key_, sample_index, first_dimension_ + first_dimension);
    if (sequence_ == SampleSequence::kStratified)
      return StratifiedSample2D(key_, sample_index, first_dimension_ + first_dimension);
    uint64_t bits = HashCombine(key_, sample_index);
    if (first_dimension != 0) bits = HashCombine(bits, first_dimension);
    return {ToUnit(bits), ToUnit(bits << 24)};
  }
  // The same stream with independent samples, whatever the sampler: for sample ids that are
  // not a sequence's indices (SQM's quadrant nodes).
  constexpr RandomStream Independent() const {
    RandomStream stream = *this;
    stream.sequence_ = SampleSequence::kIndependent;
    return stream;
  }
  constexpr uint64_t key() const { return key_; }
  constexpr SampleSequence sequence() const { return sequence_; }

 private:
  static constexpr float ToUnit(uint64_t bits) {
    return static_cast<float>(bits >> 40) * 0x1p-24f;  // 24 bits: exactly representable
  }

  uint64_t key_ = 0;
  SampleSequence sequence_ = SampleSequence::kIndependent;
  uint32_t first_dimension_ = 0;  // Sobol and stratified only
};

// The stream of one pixel for one render seed.
constexpr RandomStream PixelStream(uint64_t seed, int x, int y,
                                   SampleSequence sequence = SampleSequence::kIndependent) {
  return RandomStream(
      HashCombine(HashCombine(seed, static_cast<uint64_t>(x)), static_cast<uint64_t>(y)), sequence);
}

}  // namespace adaptrace
