#include <adaptrace/samplers/sobol_stream.h>

namespace adaptrace {

namespace {
// Past the tabulated dimensions a stream's numbers are independent (still uniform).
float Beyond(uint64_t key, uint64_t index, uint32_t dimension) {
  return static_cast<float>(HashCombine(HashCombine(key, index), dimension) >> 40) * 0x1p-24f;
}
}  // namespace

float SobolSample1D(uint64_t key, uint64_t index, uint32_t dimension) {
  if (dimension >= kSobolDimensions) return Beyond(key, index, dimension);
  return SobolStream(key).Get1D(static_cast<uint32_t>(index), dimension);
}

Vec2 SobolSample2D(uint64_t key, uint64_t index, uint32_t dimension) {
  return {SobolSample1D(key, index, dimension), SobolSample1D(key, index, dimension + 1)};
}

}  // namespace adaptrace
