#pragma once
// The Sobol sequence in base 2, by index (not Gray-code order), from the Joe-Kuo direction
// numbers that Boost.Random ships. A prefix of 2^m points is a (t, m, s)-net: in dimension 0
// and 1 together each elementary interval of area 2^-m holds exactly one point, which is what
// the doubling refinements need from their 4, 8, 16, ... samples.

#include <array>
#include <cstdint>

namespace adaptrace {

// Dimensions available; each 2D domain uses 0 and 1, each 1D domain 0.
inline constexpr int kSobolDimensions = 16;

// Sample `index` of Sobol dimension `dimension` (< kSobolDimensions) as 32 bits of a
// fraction: the value is bits * 2^-32.
uint32_t SobolBits(uint32_t index, int dimension);

// The same bits reversed (bit 0 the most significant fraction bit), from tables of 4 index
// bits at a time: the form the scrambling takes (owen_scrambling.h), at a few table reads per
// sample instead of a loop over the index bits.
uint32_t SobolBitsReversed(uint32_t index, int dimension);

// The generator matrix of one dimension: column k is what index bit k contributes.
const std::array<uint32_t, 32>& SobolColumns(int dimension);

}  // namespace adaptrace
