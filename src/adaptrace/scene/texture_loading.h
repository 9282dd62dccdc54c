#pragma once
// Texture images from files and from memory (a .glb's or a data URI's embedded image):
// PNG, JPEG, BMP, TGA... through stb_image, EXR through OpenEXR, decoded to linear RGB, and
// their mip-maps. Failures throw TextureFileError naming the image.

#include <adaptrace/scene/texture_data.h>
#include <adaptrace/util/errors.h>

#include <cstddef>
#include <filesystem>
#include <string>

namespace adaptrace {

// A texture image that cannot be used: an InputError located in the image, which keeps the
// problem apart for a caller that names the image itself (a scene file's "texture" key).
class TextureFileError : public InputError {
 public:
  TextureFileError(const std::string& image, const std::string& problem)
      : InputError(SourceLocation{image, 0}, problem), problem_(problem) {}
  const std::string& problem() const { return problem_; }

 private:
  std::string problem_;
};

// How an image's 8- or 16-bit values become linear colours: colour textures (base colour,
// emission, JSON colours) are sRGB-encoded, data textures (glTF's metallic-roughness) linear.
// EXR values are linear floats either way.
enum class TextureEncoding { kSrgb, kLinear };

// Reads and decodes an image file into a texture with all its mip levels.
Texture LoadTextureFile(const std::filesystem::path& path, TextureEncoding encoding);

// The same for an encoded image in memory; `name` stands for it in messages and as the
// texture's source.
Texture DecodeTextureImage(const unsigned char* bytes, size_t size, const std::string& name,
                           TextureEncoding encoding);

// A texture of width x height linear texels (row by row from the top), its mip levels built.
Texture MakeImageTexture(int width, int height, std::vector<Rgb> texels, std::string source);

// The procedural checker (texture_data.h).
Texture MakeCheckerTexture(float scale, const Rgb& even, const Rgb& odd);

// Level 0 given: every coarser level down to 1 x 1, each the box-filtered average of the one
// before (odd sizes are split by area, so every level keeps the image's mean, up to rounding).
void BuildMipMaps(Texture& texture);

}  // namespace adaptrace
