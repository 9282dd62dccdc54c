#include <adaptrace/samplers/stratified_stream.h>

namespace adaptrace {

float StratifiedSample1D(uint64_t key, uint64_t index, uint32_t dimension) {
  return StratifiedStream(key).Get1D(static_cast<uint32_t>(index), dimension);
}

Vec2 StratifiedSample2D(uint64_t key, uint64_t index, uint32_t dimension) {
  return StratifiedStream(key).Get2D(static_cast<uint32_t>(index), dimension);
}

}  // namespace adaptrace
