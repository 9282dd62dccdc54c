// Decoding texture images (stb_image; EXR through util/image_io.h) and building mip-maps.

#include <adaptrace/scene/texture_loading.h>
#include <adaptrace/util/errors.h>
#include <adaptrace/util/image_io.h>
#include <adaptrace/util/memory_budget.h>
#include <fmt/format.h>
#include <stb_image.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <system_error>

namespace adaptrace {

namespace {

[[noreturn]] void FailTexture(const std::string& name, const std::string& problem) {
  throw TextureFileError(name, problem);
}

// 8-bit codes to linear values, once.
const std::array<float, 256>& SrgbTable() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) t[i] = SrgbToLinear(static_cast<float>(i) / 255.0f);
    return t;
  }();
  return table;
}

// Texel count check before decoding: the levels take 4/3 of level 0 in floats.
void CheckTextureMemory(int width, int height, const std::string& name) {
  MemoryEstimate estimate;
  estimate.Add(fmt::format("a {} x {} texture and its mip-maps", width, height),
               4.0 / 3.0 * double(width) * double(height) * sizeof(Rgb));
  CheckMemory(estimate, name);
}

// The linear colour of a texel of `channels` values (grey, grey + alpha, RGB, RGBA), alpha
// ignored.
template <class T>
Rgb TexelColour(const T* values, int channels, TextureEncoding encoding) {
  const auto decode = [&](T value) {
    if constexpr (sizeof(T) == 1) {
      return encoding == TextureEncoding::kSrgb ? SrgbTable()[value]
                                                : static_cast<float>(value) / 255.0f;
    } else {
      const float encoded = static_cast<float>(value) / 65535.0f;
      return encoding == TextureEncoding::kSrgb ? SrgbToLinear(encoded) : encoded;
    }
  };
  if (channels < 3) return Rgb(decode(values[0]));
  return {decode(values[0]), decode(values[1]), decode(values[2])};
}

bool IsExr(const unsigned char* bytes, size_t size) {
  return size >= 4 && bytes[0] == 0x76 && bytes[1] == 0x2f && bytes[2] == 0x31 && bytes[3] == 0x01;
}

// The sizes of the box filter's output along one axis, and its weights: destination texel
// i averages source [i * n / m, (i + 1) * n / m), texels cut by the bounds in part.
struct Footprint1D {
  int first;
  std::vector<float> weights;  // of source texels first, first + 1, ...
};
std::vector<Footprint1D> BoxWeights(int source, int destination) {
  std::vector<Footprint1D> result(static_cast<size_t>(destination));
  const double ratio = double(source) / destination;
  for (int i = 0; i < destination; ++i) {
    const double begin = i * ratio, end = (i + 1) * ratio;
    Footprint1D& f = result[static_cast<size_t>(i)];
    f.first = static_cast<int>(std::floor(begin));
    for (int j = f.first; j < source && j < end; ++j) {
      const double overlap = std::min(end, double(j + 1)) - std::max(begin, double(j));
      f.weights.push_back(static_cast<float>(overlap / ratio));
    }
  }
  return result;
}

MipLevel Downsample(const MipLevel& level) {
  MipLevel next;
  next.width = std::max(1, level.width / 2);
  next.height = std::max(1, level.height / 2);
  const std::vector<Footprint1D> across = BoxWeights(level.width, next.width);
  const std::vector<Footprint1D> down = BoxWeights(level.height, next.height);
  // Rows first, then columns.
  std::vector<Rgb> rows(static_cast<size_t>(next.width) * level.height);
  for (int y = 0; y < level.height; ++y) {
    const Rgb* source = &level.texels[static_cast<size_t>(y) * level.width];
    for (int x = 0; x < next.width; ++x) {
      Rgb sum(0.0f);
      const Footprint1D& f = across[static_cast<size_t>(x)];
      for (size_t k = 0; k < f.weights.size(); ++k) sum += source[f.first + k] * f.weights[k];
      rows[static_cast<size_t>(y) * next.width + x] = sum;
    }
  }
  next.texels.resize(static_cast<size_t>(next.width) * next.height);
  for (int y = 0; y < next.height; ++y) {
    const Footprint1D& f = down[static_cast<size_t>(y)];
    for (int x = 0; x < next.width; ++x) {
      Rgb sum(0.0f);
      for (size_t k = 0; k < f.weights.size(); ++k)
        sum += rows[(f.first + k) * next.width + x] * f.weights[k];
      next.texels[static_cast<size_t>(y) * next.width + x] = sum;
    }
  }
  return next;
}

}  // namespace

void BuildMipMaps(Texture& texture) {
  texture.levels.resize(1);
  while (texture.levels.back().width > 1 || texture.levels.back().height > 1)
    texture.levels.push_back(Downsample(texture.levels.back()));
}

Texture MakeImageTexture(int width, int height, std::vector<Rgb> texels, std::string source) {
  Texture texture;
  texture.source = std::move(source);
  texture.kind = Texture::Kind::kImage;
  texture.levels.push_back({width, height, std::move(texels)});
  BuildMipMaps(texture);
  return texture;
}

Texture MakeCheckerTexture(float scale, const Rgb& even, const Rgb& odd) {
  Texture texture;
  texture.source = "checker";
  texture.kind = Texture::Kind::kChecker;
  texture.checker_scale = scale;
  texture.checker_colours = {even, odd};
  return texture;
}

Texture DecodeTextureImage(const unsigned char* bytes, size_t size, const std::string& name,
                           TextureEncoding encoding) {
  if (size == 0) FailTexture(name, "the image is empty");
  if (IsExr(bytes, size)) FailTexture(name, "an EXR image must be a file of its own, not embedded");
  if (size > static_cast<size_t>(std::numeric_limits<int>::max()))
    FailTexture(name, "the image is too large");
  const int length = static_cast<int>(size);
  int width = 0, height = 0, channels = 0;
  if (!stbi_info_from_memory(bytes, length, &width, &height, &channels)) {
    FailTexture(name, fmt::format("cannot decode the image ({})", stbi_failure_reason()));
  }
  CheckTextureMemory(width, height, name);
  const bool sixteen_bit = stbi_is_16_bit_from_memory(bytes, length) != 0;
  std::vector<Rgb> texels(static_cast<size_t>(width) * height);
  const auto fill = [&](const auto* values) {
    if (values == nullptr)
      FailTexture(name, fmt::format("cannot decode the image ({})", stbi_failure_reason()));
    for (size_t i = 0; i < texels.size(); ++i)
      texels[i] = TexelColour(values + i * channels, channels, encoding);
  };
  if (sixteen_bit) {
    std::unique_ptr<stbi_us, void (*)(void*)> values(
        stbi_load_16_from_memory(bytes, length, &width, &height, &channels, 0), stbi_image_free);
    fill(values.get());
  } else {
    std::unique_ptr<stbi_uc, void (*)(void*)> values(
        stbi_load_from_memory(bytes, length, &width, &height, &channels, 0), stbi_image_free);
    fill(values.get());
  }
  return MakeImageTexture(width, height, std::move(texels), name);
}

Texture LoadTextureFile(const std::filesystem::path& path, TextureEncoding encoding) {
  const std::string name = path.string();
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error))
    FailTexture(name, std::filesystem::exists(path, error) ? "the texture is not a regular file"
                                                           : "no such texture file");
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".exr") {
    Image image;
    try {
      image = ReadExr(path);
    } catch (const InputError& e) {
      FailTexture(name, fmt::format("cannot read the EXR ({})", e.what()));
    }
    return MakeImageTexture(image.width, image.height, std::move(image.pixels), name);
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) FailTexture(name, "cannot open the texture file");
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                         std::istreambuf_iterator<char>());
  if (in.bad()) FailTexture(name, "cannot read the texture file");
  return DecodeTextureImage(bytes.data(), bytes.size(), name, encoding);
}

}  // namespace adaptrace
