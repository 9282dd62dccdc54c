#pragma once
// Owen scrambling in base 2, as hashing: each bit of a fraction is flipped or not by a
// pseudo-random function of the seed and of the bits above it. A scrambled (t, m, s)-net is
// still a (t, m, s)-net (the flips permute the elementary intervals among themselves), each
// point is uniform over [0, 1), and independent seeds give independent sequences. So one
// scrambled Sobol sequence per shading point and domain is stratified in its power-of-two
// prefixes and uncorrelated with its neighbours' and its parents' sequences.

#include <adaptrace/util/random.h>

#include <cstdint>

namespace adaptrace {

constexpr uint32_t ReverseBits(uint32_t v) {
  v = ((v >> 1) & 0x55555555u) | ((v & 0x55555555u) << 1);
  v = ((v >> 2) & 0x33333333u) | ((v & 0x33333333u) << 2);
  v = ((v >> 4) & 0x0f0f0f0fu) | ((v & 0x0f0f0f0fu) << 4);
  v = ((v >> 8) & 0x00ff00ffu) | ((v & 0x00ff00ffu) << 8);
  return (v >> 16) | (v << 16);
}

// With the bits reversed, "depends only on the bits above" becomes "depends only on the bits
// below", and adding, multiplying by an odd number, and xoring with a multiple by an even
// number all keep that: bit i of the result is bit i of the input xor a function of bits < i.
// The seed enters at three places so that every level's flips depend on it. This is the
// scramble on reversed bits: input and output have their most significant fraction bit at
// bit 0.
constexpr uint32_t OwenScrambleReversed(uint32_t r, uint64_t seed) {
  const uint32_t s0 = static_cast<uint32_t>(seed), s1 = static_cast<uint32_t>(seed >> 32);
  r += s0;
  r ^= r * 0x6a09e666u;
  r *= s1 | 1u;
  r ^= r * 0xbb67ae84u;
  r += s1 ^ (s0 << 1);
  r ^= r * 0xa54ff53au;
  r *= 0x3c6ef373u;
  r ^= r * 0x510e527eu;
  return r;
}

// The same on a fraction's bits in their usual order (bits * 2^-32).
constexpr uint32_t OwenScramble(uint32_t bits, uint64_t seed) {
  return ReverseBits(OwenScrambleReversed(ReverseBits(bits), seed));
}

// The top 24 bits as a float in [0, 1): exactly representable.
constexpr float BitsToUnit(uint32_t bits) { return static_cast<float>(bits >> 8) * 0x1p-24f; }

}  // namespace adaptrace
