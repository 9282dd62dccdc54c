#pragma once
// One rendered tile as bytes, the message a worker sends the root (docs/distributed.md):
//   ResultHeader   pass, tile index, pixels rendered, the tile's RenderCounts (sums, maxima)
//   per pixel      colour (3 floats), rays by kind (4 x uint32), and for every effect the
//                  film tracks its counts (points, refined, rays, max rays: 4 x uint32)
// Pixels are row by row within the tile. With the pixels left out (film null: the `auto`
// passes send their pixels as states) the message is the header alone.

#include <adaptrace/render/film.h>
#include <adaptrace/render/tile_loop.h>

#include <cstdint>
#include <vector>

namespace adaptrace::distributed {

struct ResultHeader {
  int32_t pass = 0;
  int32_t tile = 0;
  uint64_t pixels_done = 0;
  RenderCounts counts;
};

// The bytes of one pixel for a film that tracks these effects.
size_t PixelPayloadBytes(const Film& film);

std::vector<char> PackTile(int pass, int index, const Tile& tile, const Film* film,
                           const RenderCounts& counts, uint64_t pixels_done);

// Reads a PackTile message; writes its pixels into `film` (when it is not null and the
// message has them). Throws std::runtime_error when the bytes do not fit the tile.
ResultHeader UnpackTile(const std::vector<char>& message, const std::vector<Tile>& tiles,
                        Film* film);

}  // namespace adaptrace::distributed
