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

constexpr uint64_t HashCombine(uint64_t seed, uint64_t value) {
  return MixBits(seed ^ (MixBits(value) + 0x9e3779b97f4a7c15ULL + (seed << 6) + (seed >> 2)));
}

struct Vec2 {
  float x = 0, y = 0;
};

// One stream of uniform numbers in [0, 1), addressed by sample index and dimension.
class RandomStream {
 public:
  constexpr explicit RandomStream(uint64_t key) : key_(MixBits(key)) {}
  constexpr RandomStream() = default;  // for arrays filled before use

  // A derived, statistically independent stream, e.g. for one shading point's shadow rays.
  constexpr RandomStream Child(uint64_t tag) const { return RandomStream(HashCombine(key_, tag)); }

  constexpr float Uniform(uint64_t sample_index, uint32_t dimension = 0) const {
    return ToUnit(HashCombine(HashCombine(key_, sample_index), dimension));
  }
  // Two numbers for one sample from a single 64-bit hash: its top two 24-bit fields. Half
  // the hashing of two Uniform calls, and each shadow, lens and film sample draws one.
  constexpr Vec2 Uniform2D(uint64_t sample_index, uint32_t first_dimension = 0) const {
    uint64_t bits = HashCombine(key_, sample_index);
    if (first_dimension != 0) bits = HashCombine(bits, first_dimension);
    return {ToUnit(bits), ToUnit(bits << 24)};
  }
  constexpr uint64_t key() const { return key_; }

 private:
  static constexpr float ToUnit(uint64_t bits) {
    return static_cast<float>(bits >> 40) * 0x1p-24f;  // 24 bits: exactly representable
  }

  uint64_t key_ = 0;
};

// The stream of one pixel for one render seed.
constexpr RandomStream PixelStream(uint64_t seed, int x, int y) {
  return RandomStream(
      HashCombine(HashCombine(seed, static_cast<uint64_t>(x)), static_cast<uint64_t>(y)));
}

}  // namespace adaptrace
