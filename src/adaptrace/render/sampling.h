#pragma once
// Where samples go in each domain: pixel square, shutter interval, lens, light, lobe.
// Pure functions of the sample index and its uniform numbers, so they are exactly testable.

#include <adaptrace/util/random.h>
#include <adaptrace/util/vecmath.h>

namespace adaptrace {

// Sample j of n jittered in n strata of equal area 1/n over [0,1)^2: a near-square grid of
// rows, some with one more column than others, each row as tall as its share of strata
// (a plain sqrt(n) x sqrt(n) grid when n is a square).
Vec2 StratifiedSample(int j, int n, Vec2 u);

// Motion blur times as fractions of the shutter: sample j of n evenly spread (the midpoint
// of slice j; the paper's "timestep = exposure / N"), or jittered inside slice j.
inline float EvenTime(int j, int n) {
  return (static_cast<float>(j) + 0.5f) / static_cast<float>(n);
}
inline float JitteredTime(int j, int n, float u) {
  return (static_cast<float>(j) + u) / static_cast<float>(n);
}

// A permutation of [0, n) chosen by `seed`: i's image. For pairing the strata of two domains
// of one sample (a pixel's film cell j and shutter slice j would otherwise move together).
// Cycle walking over an invertible mix of the next power of two's bits, so every seed gives
// a bijection.
int PermutedIndex(int i, int n, uint64_t seed);

// Phong exponent of the glossy lobe for a roughness in (0, 1]: the usual 2 / r^2 - 2.
float GlossyExponent(float roughness);

// A direction around `axis` (unit) with density proportional to cos^exponent of the angle
// to it: the normalised Phong lobe, importance-sampled.
Vec3 SamplePhongLobe(const Vec3& axis, float exponent, Vec2 u);
// The same for `count` samples around one axis: directions[i] from u[i], four or eight at a
// time in SIMD lanes; SamplePhongLobe is one lane of it, so the two give the same bits.
// These and SortLobeSamples are defined with the lane forms (packets/lobe_packets.cpp).
void SamplePhongLobes(const Vec3& axis, float exponent, const Vec2* u, int count, Vec3* directions);
// Sample i around axes[i] with exponents[i]: lanes with lobes of their own (a packet's
// glossy paths), each with the bits SamplePhongLobe gives it.
void SamplePhongLobes(const Vec3* axes, const float* exponents, const Vec2* u, int count,
                      Vec3* directions);

// The most lobe samples SortLobeSamples orders at once.
inline constexpr int kMaxSortedLobeSamples = 256;
// order[0, count), count <= kMaxSortedLobeSamples: the indices of the lobe samples u[0, count)
// by the cell of an 8 x 8 grid over the unit square they fall in, the cells in Morton order
// (a counting sort; within a cell in index order). The cells hold about equally many samples,
// and the samples of a cell or of neighbouring cells map to nearby directions: a packet of
// consecutive rays in this order traverses less of the scene than one of random directions.
void SortLobeSamples(const Vec2* u, int count, int* order);

}  // namespace adaptrace
