#include <adaptrace/samplers/owen_scrambling.h>
#include <adaptrace/samplers/sobol.h>

#include <boost/random/sobol.hpp>

namespace adaptrace {

namespace {
using Columns = std::array<uint32_t, 32>;

// Bratley and Fox's recurrence: a dimension's primitive polynomial of degree s with
// coefficients a_1..a_{s-1}, its first s direction integers m_1..m_s from the table, then
//   m_k = 2 a_1 m_{k-1} ^ 4 a_2 m_{k-2} ^ ... ^ 2^s m_{k-s} ^ m_{k-s},
// and column k (0-based) is m_{k+1} placed at bit 31 - k.
Columns DimensionColumns(int dimension) {
  Columns columns{};
  if (dimension == 0) {  // van der Corput: the bits of the index reversed
    for (int k = 0; k < 32; ++k) columns[k] = 1u << (31 - k);
    return columns;
  }
  using Table = boost::random::default_sobol_table;
  const uint32_t polynomial = Table::polynomial(static_cast<size_t>(dimension - 1));
  int degree = 0;
  while ((polynomial >> (degree + 1)) != 0) ++degree;
  std::array<uint32_t, 32> m{};
  for (int k = 0; k < degree && k < 32; ++k)
    m[k] = Table::minit(static_cast<size_t>(dimension - 1), static_cast<size_t>(k));
  for (int k = degree; k < 32; ++k) {
    uint32_t value = m[k - degree] ^ (m[k - degree] << degree);
    for (int j = 1; j < degree; ++j)
      if ((polynomial >> (degree - j)) & 1u) value ^= m[k - j] << j;
    m[k] = value;
  }
  for (int k = 0; k < 32; ++k) columns[k] = m[k] << (31 - k);
  return columns;
}

// nibbles[d][n][v]: the reversed columns of index bits 4n .. 4n + 3 that v selects, xored.
using Nibbles = std::array<std::array<uint32_t, 16>, 8>;

Nibbles DimensionNibbles(const Columns& columns) {
  Nibbles nibbles{};
  for (int n = 0; n < 8; ++n)
    for (uint32_t v = 0; v < 16; ++v)
      for (int b = 0; b < 4; ++b)
        if ((v >> b) & 1u) nibbles[n][v] ^= ReverseBits(columns[4 * n + b]);
  return nibbles;
}

struct SobolTable {
  std::array<Columns, kSobolDimensions> dimensions;
  std::array<Nibbles, kSobolDimensions> nibbles;
  SobolTable() {
    for (int d = 0; d < kSobolDimensions; ++d) {
      dimensions[d] = DimensionColumns(d);
      nibbles[d] = DimensionNibbles(dimensions[d]);
    }
  }
};

const SobolTable& Table() {
  static const SobolTable table;
  return table;
}
}  // namespace

const std::array<uint32_t, 32>& SobolColumns(int dimension) {
  return Table().dimensions[dimension];
}

uint32_t SobolBits(uint32_t index, int dimension) {
  const Columns& columns = Table().dimensions[dimension];
  uint32_t bits = 0;
  for (int k = 0; index != 0; ++k, index >>= 1)
    if (index & 1u) bits ^= columns[k];
  return bits;
}

uint32_t SobolBitsReversed(uint32_t index, int dimension) {
  const Nibbles& nibbles = Table().nibbles[dimension];
  uint32_t bits = 0;
  for (int n = 0; index != 0; ++n, index >>= 4) bits ^= nibbles[n][index & 15u];
  return bits;
}

}  // namespace adaptrace
