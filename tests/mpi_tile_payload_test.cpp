// The tile message the workers send the root (distributed/tile_payload.h): what is packed
// comes back the same, only the tile's pixels are touched, and a message that does not fit
// its tile is refused. Needs no mpirun.

#include <adaptrace/distributed/tile_payload.h>
#include <gtest/gtest.h>

#include <cstring>

namespace adaptrace::distributed {
namespace {

std::array<bool, kEffectCount> Tracked(std::initializer_list<Effect> effects) {
  std::array<bool, kEffectCount> tracked{};
  for (Effect e : effects) tracked[static_cast<int>(e)] = true;
  return tracked;
}

// Distinct colour and counts for every pixel.
void Fill(Film& film) {
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) {
      PixelCounts counts;
      const uint32_t k = static_cast<uint32_t>(y * film.width() + x);
      counts.rays = {k + 1, 2 * k, 3 * k, k % 7};
      for (int e = 0; e < kEffectCount; ++e)
        counts.effects[e] = {k + e, k % 3, 4 * k + e, k % 5 + static_cast<uint32_t>(e)};
      film.Set(x, y, Rgb(0.25f * x, 0.5f * y, 1.0f / (k + 1)), counts);
    }
}

TEST(MpiTilePayload, PixelsAndCountsComeBackTheSame) {
  const std::array<bool, kEffectCount> tracked = Tracked({Effect::kAa, Effect::kShadows});
  Film source(20, 12, tracked);
  Fill(source);
  const std::vector<Tile> tiles = MakeTiles(20, 12, 8);  // edge tiles are smaller
  RenderCounts counts;
  counts.rays.camera = 123;
  counts.effect(Effect::kShadows).max_rays_per_point = 77;
  counts.nonfinite = 5;
  Film target(20, 12, tracked);
  for (size_t t = 0; t < tiles.size(); ++t) {
    const Tile& tile = tiles[t];
    const std::vector<char> message =
        PackTile(3, static_cast<int>(t), tile, &source, counts, 42 + t);
    const size_t pixels = static_cast<size_t>(tile.x1 - tile.x0) * (tile.y1 - tile.y0);
    // Colour, rays by kind and the two tracked effects' counts per pixel.
    EXPECT_EQ(message.size(),
              sizeof(ResultHeader) +
                  pixels * (sizeof(Rgb) + 16 + 2 * sizeof(BasicEffectCounts<uint32_t>)));
    const ResultHeader header = UnpackTile(message, tiles, &target);
    EXPECT_EQ(header.pass, 3);
    EXPECT_EQ(header.tile, static_cast<int>(t));
    EXPECT_EQ(header.pixels_done, 42 + t);
    EXPECT_EQ(header.counts.rays.camera, 123u);
    EXPECT_EQ(header.counts.effect(Effect::kShadows).max_rays_per_point, 77u);
    EXPECT_EQ(header.counts.nonfinite, 5u);
  }
  for (int y = 0; y < 12; ++y)
    for (int x = 0; x < 20; ++x) {
      EXPECT_EQ(std::memcmp(&target.colour(x, y), &source.colour(x, y), sizeof(Rgb)), 0);
      EXPECT_EQ(target.rays(x, y).total(), source.rays(x, y).total());
      EXPECT_EQ(target.rays(x, y).refraction, source.rays(x, y).refraction);
      for (Effect e : {Effect::kAa, Effect::kShadows}) {
        EXPECT_EQ(target.effect(e, x, y).rays, source.effect(e, x, y).rays);
        EXPECT_EQ(target.effect(e, x, y).refined, source.effect(e, x, y).refined);
        EXPECT_EQ(target.effect(e, x, y).max_rays_per_point,
                  source.effect(e, x, y).max_rays_per_point);
      }
    }
}

TEST(MpiTilePayload, WithoutAFilmOnlyTheHeaderTravels) {
  Film film(16, 16);
  const std::vector<Tile> tiles = MakeTiles(16, 16, 16);
  const std::vector<char> message = PackTile(1, 0, tiles[0], nullptr, {}, 9);
  EXPECT_EQ(message.size(), sizeof(ResultHeader));
  EXPECT_EQ(UnpackTile(message, tiles, &film).pixels_done, 9u);
  EXPECT_EQ(UnpackTile(message, tiles, nullptr).tile, 0);
}

TEST(MpiTilePayload, AMessageThatDoesNotFitIsRefused) {
  Film film(16, 16, Tracked({Effect::kAa}));
  Fill(film);
  const std::vector<Tile> tiles = MakeTiles(16, 16, 8);
  std::vector<char> message = PackTile(1, 2, tiles[2], &film, {}, 64);
  std::vector<char> short_message(message.begin(), message.end() - 1);
  EXPECT_THROW(UnpackTile(short_message, tiles, &film), std::runtime_error);
  std::vector<char> tiny(message.begin(), message.begin() + 10);
  EXPECT_THROW(UnpackTile(tiny, tiles, &film), std::runtime_error);
  // A film that tracks other effects expects other sizes.
  Film other(16, 16, Tracked({Effect::kAa, Effect::kGlossy}));
  EXPECT_THROW(UnpackTile(message, tiles, &other), std::runtime_error);
  // A tile index out of range.
  ResultHeader header;
  header.tile = 99;
  std::vector<char> bad(sizeof(header));
  std::memcpy(bad.data(), &header, sizeof(header));
  EXPECT_THROW(UnpackTile(bad, tiles, &film), std::runtime_error);
}

}  // namespace
}  // namespace adaptrace::distributed
