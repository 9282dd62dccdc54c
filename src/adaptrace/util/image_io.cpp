#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <adaptrace/util/errors.h>
#include <adaptrace/util/image_io.h>
#include <adaptrace/util/output_file.h>
#include <fmt/format.h>
#include <stb_image.h>
#include <stb_image_write.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstring>
#include <fstream>
#include <set>
#include <string>
#include <system_error>
#include <vector>

namespace adaptrace {

namespace {

static_assert(sizeof(Rgb) == 3 * sizeof(float), "EXR slices assume packed Rgb pixels");

[[noreturn]] void FailWrite(const std::filesystem::path& path, const std::string& reason) {
  throw InputError(fmt::format("cannot write {}: {}", path.string(), reason));
}

[[noreturn]] void FailRead(const std::filesystem::path& path, const std::string& reason) {
  throw InputError(fmt::format("cannot read {}: {}", path.string(), reason));
}

void CheckImageShape(const std::filesystem::path& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0) {
    FailWrite(path, fmt::format("image is {}x{}; both sides must be positive", image.width,
                                image.height));
  }
  const size_t pixel_count = static_cast<size_t>(image.width) * static_cast<size_t>(image.height);
  if (image.pixels.size() != pixel_count) {
    FailWrite(path, fmt::format("image has {} pixels, expected {}x{}", image.pixels.size(),
                                image.width, image.height));
  }
}

std::vector<char> ReadFileBytes(const std::filesystem::path& path) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (!std::filesystem::exists(status)) FailRead(path, "file does not exist");
  if (!std::filesystem::is_regular_file(status)) FailRead(path, "not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) FailRead(path, std::strerror(errno));
  const auto size = std::filesystem::file_size(path, error);
  if (error) FailRead(path, error.message());
  std::vector<char> bytes(size);
  if (!in.read(bytes.data(), static_cast<std::streamsize>(size))) FailRead(path, "read error");
  return bytes;
}

// The exact sRGB curves in double; the float API rounds once at the end.
double EncodeSrgb(double linear) {
  return linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
}
double DecodeSrgb(double encoded) {
  return encoded <= 0.04045 ? encoded / 12.92 : std::pow((encoded + 0.055) / 1.055, 2.4);
}

// Linear values at which the nearest 8-bit code steps from k to k + 1. Comparing against them
// rounds to the nearest code of the exact curve, with no pow() per pixel.
const std::array<double, 255>& SrgbCodeThresholds() {
  static const std::array<double, 255> thresholds = [] {
    std::array<double, 255> t{};
    for (int k = 0; k < 255; ++k) t[k] = DecodeSrgb((k + 0.5) / 255.0);
    return t;
  }();
  return thresholds;
}

const std::array<float, 256>& SrgbCodeToLinear() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int k = 0; k < 256; ++k) t[k] = static_cast<float>(DecodeSrgb(k / 255.0));
    return t;
  }();
  return table;
}

// An in-memory Imf::OStream: the EXR is complete (line offset table included, which
// OpenEXR writes in a destructor that swallows errors) before any byte reaches the disk.
class MemoryOStream final : public Imf::OStream {
 public:
  MemoryOStream() : Imf::OStream("memory") {}
  void write(const char c[], int n) override {
    if (n <= 0) return;
    const size_t end = position_ + static_cast<size_t>(n);
    if (end > bytes_.size()) bytes_.resize(end);
    std::memcpy(bytes_.data() + position_, c, static_cast<size_t>(n));
    position_ = end;
  }
  uint64_t tellp() override { return position_; }
  void seekp(uint64_t position) override { position_ = position; }
  const std::vector<char>& bytes() const { return bytes_; }

 private:
  std::vector<char> bytes_;
  size_t position_ = 0;
};

bool IsColourChannel(const std::string& name) { return name == "R" || name == "G" || name == "B"; }

std::string LowerCaseExtension(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return extension;
}

}  // namespace

float LinearToSrgb(float linear) {
  if (std::isnan(linear)) return 0.0f;
  return static_cast<float>(EncodeSrgb(linear));
}

float SrgbToLinear(float encoded) {
  if (std::isnan(encoded)) return 0.0f;
  return static_cast<float>(DecodeSrgb(encoded));
}

uint8_t ToSrgb8(float linear) {
  if (std::isnan(linear)) return 0;
  const std::array<double, 255>& thresholds = SrgbCodeThresholds();
  // Number of thresholds at or below the value: ties round up, and out-of-range values clamp.
  return static_cast<uint8_t>(
      std::upper_bound(thresholds.begin(), thresholds.end(), static_cast<double>(linear)) -
      thresholds.begin());
}

void WritePng(const std::filesystem::path& path, const Image& image) {
  CheckImageShape(path, image);
  // stb_image_write computes buffer sizes in int.
  if ((3 * static_cast<size_t>(image.width) + 1) * static_cast<size_t>(image.height) > INT_MAX) {
    FailWrite(path, fmt::format("{}x{} is too large for a PNG", image.width, image.height));
  }
  std::vector<unsigned char> codes(image.pixels.size() * 3);
  for (size_t i = 0; i < image.pixels.size(); ++i) {
    codes[3 * i + 0] = ToSrgb8(image.pixels[i].x);
    codes[3 * i + 1] = ToSrgb8(image.pixels[i].y);
    codes[3 * i + 2] = ToSrgb8(image.pixels[i].z);
  }
  std::vector<char> png;
  const auto append = [](void* context, void* data, int size) {
    auto* out = static_cast<std::vector<char>*>(context);
    out->insert(out->end(), static_cast<char*>(data), static_cast<char*>(data) + size);
  };
  if (stbi_write_png_to_func(append, &png, image.width, image.height, 3, codes.data(),
                             3 * image.width) == 0) {
    FailWrite(path, "PNG encoding failed");
  }
  WriteFileAtomically(path, png.data(), png.size());
}

void WriteExr(const std::filesystem::path& path, const Image& image) {
  CheckImageShape(path, image);
  const size_t pixel_count = image.pixels.size();
  std::set<std::string> layer_names;
  for (const ImageLayer& layer : image.layers) {
    if (layer.name.empty()) FailWrite(path, "an image layer has no name");
    if (IsColourChannel(layer.name)) {
      FailWrite(path,
                fmt::format("image layer name \"{}\" is taken by a colour channel", layer.name));
    }
    if (!layer_names.insert(layer.name).second) {
      FailWrite(path, fmt::format("two image layers are named \"{}\"", layer.name));
    }
    if (layer.values.size() != pixel_count) {
      FailWrite(path, fmt::format("image layer \"{}\" has {} values, expected {}", layer.name,
                                  layer.values.size(), pixel_count));
    }
  }

  MemoryOStream stream;
  try {
    Imf::Header header(image.width, image.height);
    header.compression() = Imf::ZIP_COMPRESSION;  // lossless, so floats survive bit for bit
    Imf::FrameBuffer frame;
    const size_t pixel_stride = sizeof(Rgb);
    const size_t row_stride = pixel_stride * static_cast<size_t>(image.width);
    const char* base = reinterpret_cast<const char*>(image.pixels.data());
    const char* colour_channels[3] = {"R", "G", "B"};
    for (int c = 0; c < 3; ++c) {
      header.channels().insert(colour_channels[c], Imf::Channel(Imf::FLOAT));
      frame.insert(colour_channels[c],
                   Imf::Slice(Imf::FLOAT, const_cast<char*>(base + c * sizeof(float)), pixel_stride,
                              row_stride));
    }
    for (const ImageLayer& layer : image.layers) {
      header.channels().insert(layer.name, Imf::Channel(Imf::FLOAT));
      frame.insert(
          layer.name,
          Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(const_cast<float*>(layer.values.data())),
                     sizeof(float), sizeof(float) * static_cast<size_t>(image.width)));
    }
    Imf::OutputFile file(stream, header);
    file.setFrameBuffer(frame);
    file.writePixels(image.height);
  } catch (const std::exception& e) {
    FailWrite(path, e.what());
  }
  WriteFileAtomically(path, stream.bytes().data(), stream.bytes().size());
}

Image ReadPng(const std::filesystem::path& path) {
  const std::vector<char> bytes = ReadFileBytes(path);
  static constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (bytes.size() < sizeof(kSignature) || std::memcmp(bytes.data(), kSignature, 8) != 0) {
    FailRead(path, "not a PNG file");
  }
  if (bytes.size() > INT_MAX) FailRead(path, "PNG file is too large");
  int width = 0, height = 0, channels_in_file = 0;
  unsigned char* codes =
      stbi_load_from_memory(reinterpret_cast<const unsigned char*>(bytes.data()),
                            static_cast<int>(bytes.size()), &width, &height, &channels_in_file, 3);
  if (codes == nullptr) {
    FailRead(path, fmt::format("corrupt PNG ({})", stbi_failure_reason()));
  }
  const std::array<float, 256>& to_linear = SrgbCodeToLinear();
  Image image;
  try {
    image = Image(width, height);
  } catch (...) {
    stbi_image_free(codes);
    throw;
  }
  for (size_t i = 0; i < image.pixels.size(); ++i) {
    image.pixels[i] =
        Rgb(to_linear[codes[3 * i]], to_linear[codes[3 * i + 1]], to_linear[codes[3 * i + 2]]);
  }
  stbi_image_free(codes);
  return image;
}

Image ReadExr(const std::filesystem::path& path) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (!std::filesystem::exists(status)) FailRead(path, "file does not exist");
  if (!std::filesystem::is_regular_file(status)) FailRead(path, "not a regular file");
  try {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i window = file.header().dataWindow();
    const int64_t width = int64_t{window.max.x} - window.min.x + 1;
    const int64_t height = int64_t{window.max.y} - window.min.y + 1;
    if (width <= 0 || height <= 0 || width > INT_MAX || height > INT_MAX) {
      FailRead(path, fmt::format("bad EXR data window {}x{}", width, height));
    }
    const Imf::ChannelList& channels = file.header().channels();
    for (const char* name : {"R", "G", "B"}) {
      if (channels.findChannel(name) == nullptr) {
        FailRead(path, fmt::format("EXR has no \"{}\" channel", name));
      }
    }
    Image image(static_cast<int>(width), static_cast<int>(height));
    const size_t pixel_count = image.pixels.size();
    Imf::FrameBuffer frame;
    const size_t pixel_stride = sizeof(Rgb);
    char* base = reinterpret_cast<char*>(image.pixels.data());
    const char* colour_channels[3] = {"R", "G", "B"};
    for (int c = 0; c < 3; ++c) {
      frame.insert(colour_channels[c],
                   Imf::Slice::Make(Imf::FLOAT, base + c * sizeof(float), window, pixel_stride,
                                    pixel_stride * static_cast<size_t>(width)));
    }
    for (auto channel = channels.begin(); channel != channels.end(); ++channel) {
      if (IsColourChannel(channel.name())) continue;
      image.layers.push_back({channel.name(), std::vector<float>(pixel_count)});
    }
    for (ImageLayer& layer : image.layers) {
      frame.insert(layer.name,
                   Imf::Slice::Make(Imf::FLOAT, layer.values.data(), window, sizeof(float),
                                    sizeof(float) * static_cast<size_t>(width)));
    }
    file.setFrameBuffer(frame);
    file.readPixels(window.min.y, window.max.y);
    return image;
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    FailRead(path, e.what());
  }
}

Image ReadImage(const std::filesystem::path& path) {
  const std::string extension = LowerCaseExtension(path);
  if (extension == ".png") return ReadPng(path);
  if (extension == ".exr") return ReadExr(path);
  FailRead(path, "unsupported image format (expected .png or .exr)");
}

}  // namespace adaptrace
