#include <adaptrace/distributed/tile_payload.h>
#include <fmt/format.h>

#include <cstring>
#include <stdexcept>
#include <type_traits>

namespace adaptrace::distributed {

namespace {

static_assert(std::is_trivially_copyable_v<ResultHeader>, "sent as bytes");

template <class T>
void Put(std::vector<char>& out, const T& value) {
  const size_t at = out.size();
  out.resize(at + sizeof(T));
  std::memcpy(out.data() + at, &value, sizeof(T));
}

template <class T>
T Take(const char*& in) {
  T value;
  std::memcpy(&value, in, sizeof(T));
  in += sizeof(T);
  return value;
}

size_t TilePixels(const Tile& t) { return static_cast<size_t>(t.x1 - t.x0) * (t.y1 - t.y0); }

}  // namespace

size_t PixelPayloadBytes(const Film& film) {
  size_t bytes = sizeof(Rgb) + sizeof(BasicRayCounts<uint32_t>);
  for (Effect e : kAllEffects)
    if (film.tracks(e)) bytes += sizeof(BasicEffectCounts<uint32_t>);
  return bytes;
}

std::vector<char> PackTile(int pass, int index, const Tile& tile, const Film* film,
                           const RenderCounts& counts, uint64_t pixels_done) {
  std::vector<char> out;
  out.reserve(sizeof(ResultHeader) + (film ? TilePixels(tile) * PixelPayloadBytes(*film) : 0));
  Put(out, ResultHeader{pass, index, pixels_done, counts});
  if (!film) return out;
  for (int y = tile.y0; y < tile.y1; ++y)
    for (int x = tile.x0; x < tile.x1; ++x) {
      Put(out, film->colour(x, y));
      Put(out, film->rays(x, y));
      for (Effect e : kAllEffects)
        if (film->tracks(e)) Put(out, film->effect(e, x, y));
    }
  return out;
}

ResultHeader UnpackTile(const std::vector<char>& message, const std::vector<Tile>& tiles,
                        Film* film) {
  if (message.size() < sizeof(ResultHeader))
    throw std::runtime_error(
        fmt::format("a tile message of {} bytes is too short", message.size()));
  const char* in = message.data();
  const ResultHeader header = Take<ResultHeader>(in);
  if (header.tile < 0 || static_cast<size_t>(header.tile) >= tiles.size())
    throw std::runtime_error(
        fmt::format("a tile message names tile {} of {}", header.tile, tiles.size()));
  if (message.size() == sizeof(ResultHeader)) return header;
  const Tile& tile = tiles[static_cast<size_t>(header.tile)];
  if (!film || message.size() != sizeof(ResultHeader) + TilePixels(tile) * PixelPayloadBytes(*film))
    throw std::runtime_error(
        fmt::format("tile {}'s message has {} bytes, not the tile's", header.tile, message.size()));
  for (int y = tile.y0; y < tile.y1; ++y)
    for (int x = tile.x0; x < tile.x1; ++x) {
      const Rgb colour = Take<Rgb>(in);
      PixelCounts counts;
      counts.rays = Take<BasicRayCounts<uint32_t>>(in);
      for (Effect e : kAllEffects)
        if (film->tracks(e)) counts.effect(e) = Take<BasicEffectCounts<uint32_t>>(in);
      film->Set(x, y, colour, counts);
    }
  return header;
}

}  // namespace adaptrace::distributed
