#include <adaptrace/render/sampling.h>

#include <algorithm>
#include <cassert>
#include <cmath>

namespace adaptrace {

Vec2 StratifiedSample(int j, int n, Vec2 u) {
  n = std::max(n, 1);
  j %= n;
  const int cols = std::max(1, static_cast<int>(std::lround(std::sqrt(static_cast<double>(n)))));
  const int rows = (n + cols - 1) / cols;
  if (cols * rows == n) {  // an exact grid
    const int cx = j % cols, cy = j / cols;
    return {(static_cast<float>(cx) + u.x) / static_cast<float>(cols),
            (static_cast<float>(cy) + u.y) / static_cast<float>(rows)};
  }
  // Otherwise a full grid would leave strata without a sample, a part of the pixel never
  // sampled. Keep n strata of area 1/n each: the first `wide` rows get one column more than
  // the others, and each row is as tall as its share of the strata.
  const int narrow = n / rows, wide = n % rows;
  const int wide_strata = wide * (narrow + 1);
  int row, col, row_cols;
  if (j < wide_strata) {
    row = j / (narrow + 1), col = j % (narrow + 1), row_cols = narrow + 1;
  } else {
    row = wide + (j - wide_strata) / narrow, col = (j - wide_strata) % narrow, row_cols = narrow;
  }
  const int row_start = row * narrow + std::min(row, wide);  // strata in the rows above
  return {
      (static_cast<float>(col) + u.x) / static_cast<float>(row_cols),
      (static_cast<float>(row_start) + u.y * static_cast<float>(row_cols)) / static_cast<float>(n)};
}

int PermutedIndex(int i, int n, uint64_t seed) {
  if (n <= 1) return 0;
  uint32_t mask = 1;
  while (mask < static_cast<uint32_t>(n - 1)) mask = mask << 1 | 1;
  const uint32_t a = static_cast<uint32_t>(seed), b = static_cast<uint32_t>(seed >> 32);
  uint32_t v = static_cast<uint32_t>(i);
  do {  // each step is a bijection of [0, mask]: xor, odd multiply, xorshift, all mod 2^k
    v ^= a & mask;
    v = (v * (b | 1)) & mask;
    v ^= (v & mask) >> 1 ^ (v & mask) >> 3;
    v = (v * 0x2c1b3c6du + (a >> 8)) & mask;
    v ^= v >> 2;
    v &= mask;
  } while (v >= static_cast<uint32_t>(n));
  return static_cast<int>(v);
}

float GlossyExponent(float roughness) {
  const float r = std::max(roughness, 1e-3f);
  return std::max(0.0f, 2.0f / (r * r) - 2.0f);
}

Vec3 SamplePhongLobe(const Vec3& axis, float exponent, Vec2 u) {
  Vec3 direction;
  SamplePhongLobes(axis, exponent, &u, 1, &direction);
  return direction;
}

}  // namespace adaptrace
