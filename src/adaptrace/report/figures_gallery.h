#pragma once
// The gallery of `adaptrace figures`: DIR/index.html with one card per figure linking
// DIR/<fig>/index.html, and DIR/figures.json with every figure's results.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace adaptrace {

struct GalleryEntry {
  std::string name;       // "fig3": also the folder under the gallery
  std::string title;      // "Figures 3 and 4: antialiasing"
  std::string caption;    // the paper's caption
  std::string thumbnail;  // relative to the gallery, e.g. "fig3/e-tum-eps-0.05.png"
  int width = 0, height = 0;
  nlohmann::ordered_json summary;  // the report's results.json
};

// Creates the gallery's folder (the figures' reports go inside it) and checks a file can be
// written there; InputError otherwise.
void PrepareGalleryFolder(const std::filesystem::path& dir);

std::string GalleryHtml(const std::vector<GalleryEntry>& entries, double seconds);
// Writes DIR/index.html and DIR/figures.json together (StagedFolder): both or neither.
void WriteGallery(const std::filesystem::path& dir, const std::vector<GalleryEntry>& entries,
                  double seconds);

}  // namespace adaptrace
