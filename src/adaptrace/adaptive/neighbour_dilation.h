#pragma once
// Neighbour dilation for image-wide `auto` passes: a pixel goes on sampling while it or any
// of its 8 neighbours asks for more. Error estimates are noisy and features have edges;
// spreading the decision one pixel keeps a pixel from stopping next to one that has just
// found something. Pure functions over row-major masks (1 = asks), so they test alone.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace adaptrace {

// The mask dilated by one pixel in all 8 directions.
inline std::vector<uint8_t> DilateOverNeighbours(int width, int height,
                                                 const std::vector<uint8_t>& asks) {
  std::vector<uint8_t> out(asks.size(), 0);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      if (!asks[static_cast<size_t>(y) * width + x]) continue;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx >= 0 && nx < width && ny >= 0 && ny < height)
            out[static_cast<size_t>(ny) * width + nx] = 1;
        }
    }
  return out;
}

// Whether `differs(a, b)` holds between pixel (x, y) and any of its 8 neighbours.
template <class Differs>
bool AnyNeighbour(int width, int height, int x, int y, Differs&& differs) {
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const int nx = x + dx, ny = y + dy;
      if ((dx || dy) && nx >= 0 && nx < width && ny >= 0 && ny < height &&
          differs(static_cast<size_t>(y) * width + x, static_cast<size_t>(ny) * width + nx))
        return true;
    }
  return false;
}

}  // namespace adaptrace
