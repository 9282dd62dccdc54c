#include <adaptrace/util/errors.h>
#include <adaptrace/util/image_io.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "test_support.h"

namespace adaptrace {
namespace {

namespace fs = std::filesystem;

using testing::ScratchDir;
const auto& ReadBytes = testing::ReadText;

// Values in and beyond [0, 1], with a few exact code points and awkward floats.
Image TestImage(int width, int height) {
  Image image(width, height);
  std::mt19937 random(7);
  std::uniform_real_distribution<float> value(-0.1f, 1.2f);
  for (Rgb& pixel : image.pixels) pixel = Rgb(value(random), value(random), value(random));
  image.pixels[0] = Rgb(0.0f, 1.0f, 0.5f);
  image.pixels[1] = Rgb(std::numeric_limits<float>::quiet_NaN(), 1e30f, -1e30f);
  return image;
}

template <typename Function>
std::string ErrorOf(Function&& function) {
  try {
    function();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

TEST(SrgbCurve, KnownValues) {
  EXPECT_EQ(LinearToSrgb(0.0f), 0.0f);
  EXPECT_FLOAT_EQ(LinearToSrgb(1.0f), 1.0f);
  EXPECT_FLOAT_EQ(LinearToSrgb(0.002f), 0.002f * 12.92f);  // linear toe
  EXPECT_NEAR(LinearToSrgb(0.18f), 0.46135613f, 1e-6f);    // middle grey
  EXPECT_NEAR(SrgbToLinear(0.5f), 0.21404114f, 1e-6f);
  EXPECT_EQ(LinearToSrgb(std::numeric_limits<float>::quiet_NaN()), 0.0f);
  EXPECT_EQ(SrgbToLinear(std::numeric_limits<float>::quiet_NaN()), 0.0f);
}

TEST(SrgbCurve, RoundTrips) {
  for (int i = 0; i <= 10000; ++i) {
    const float x = i / 10000.0f;
    EXPECT_NEAR(SrgbToLinear(LinearToSrgb(x)), x, 1e-6f) << x;
    EXPECT_NEAR(LinearToSrgb(SrgbToLinear(x)), x, 1e-6f) << x;
  }
}

TEST(SrgbCurve, ToSrgb8RoundsToTheNearestCode) {
  for (int i = 0; i <= 100000; ++i) {
    const float linear = i / 100000.0f;
    const double exact = LinearToSrgb(linear) * 255.0;
    const int code = ToSrgb8(linear);
    EXPECT_LE(std::abs(code - exact), 0.5 + 1e-4) << linear;
  }
  for (int code = 0; code < 256; ++code) {
    EXPECT_EQ(ToSrgb8(SrgbToLinear(code / 255.0f)), code);
  }
  EXPECT_EQ(ToSrgb8(-1.0f), 0);
  EXPECT_EQ(ToSrgb8(7.0f), 255);
  EXPECT_EQ(ToSrgb8(std::numeric_limits<float>::infinity()), 255);
  EXPECT_EQ(ToSrgb8(-std::numeric_limits<float>::infinity()), 0);
  EXPECT_EQ(ToSrgb8(std::numeric_limits<float>::quiet_NaN()), 0);
}

TEST(Png, ReadsBackWhatWasWritten) {
  ScratchDir dir;
  const Image written = TestImage(37, 21);
  const fs::path path = dir.path() / "out.png";
  WritePng(path, written);
  const Image read = ReadPng(path);
  ASSERT_EQ(read.width, written.width);
  ASSERT_EQ(read.height, written.height);
  EXPECT_TRUE(read.layers.empty());
  for (size_t i = 0; i < written.pixels.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      const float original = written.pixels[i][c];
      const float back = read.pixels[i][c];
      EXPECT_EQ(ToSrgb8(back), ToSrgb8(original)) << "pixel " << i << " channel " << c;
      const float clamped = std::isnan(original) ? 0.0f : std::clamp(original, 0.0f, 1.0f);
      EXPECT_NEAR(LinearToSrgb(back), LinearToSrgb(clamped), 0.5f / 255 + 1e-6f);
    }
  }
  EXPECT_EQ(ReadImage(path).pixels.size(), written.pixels.size());
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"out.png"});
}

TEST(Png, OutputIsDeterministicAndReplacesAnOldFile) {
  ScratchDir dir;
  const Image image = TestImage(16, 9);
  WritePng(dir.path() / "a.png", image);
  WritePng(dir.path() / "b.png", Image(1, 1));
  WritePng(dir.path() / "b.png", image);  // overwrites
  EXPECT_EQ(ReadBytes(dir.path() / "a.png"), ReadBytes(dir.path() / "b.png"));
  EXPECT_EQ(dir.Entries(), (std::vector<std::string>{"a.png", "b.png"}));
}

TEST(Exr, ReadsBackBitExactWithLayers) {
  ScratchDir dir;
  Image written = TestImage(13, 7);
  written.pixels[2] =
      Rgb(-0.0f, std::numeric_limits<float>::denorm_min(), std::numeric_limits<float>::infinity());
  ImageLayer rays{"rays.aa", {}}, variance{"variance", {}};
  for (size_t i = 0; i < written.pixels.size(); ++i) {
    rays.values.push_back(static_cast<float>(i * 3));
    variance.values.push_back(1.0f / static_cast<float>(i + 1));
  }
  written.layers = {rays, variance};
  const fs::path path = dir.path() / "out.exr";
  WriteExr(path, written);

  const Image read = ReadExr(path);
  ASSERT_EQ(read.width, written.width);
  ASSERT_EQ(read.height, written.height);
  ASSERT_EQ(read.pixels.size(), written.pixels.size());
  EXPECT_EQ(
      std::memcmp(read.pixels.data(), written.pixels.data(), written.pixels.size() * sizeof(Rgb)),
      0);
  ASSERT_EQ(read.layers.size(), 2u);  // in channel-name order
  EXPECT_EQ(read.layers[0].name, "rays.aa");
  EXPECT_EQ(read.layers[0].values, rays.values);
  EXPECT_EQ(read.layers[1].name, "variance");
  EXPECT_EQ(read.layers[1].values, variance.values);
  EXPECT_EQ(ReadImage(dir.path() / "out.exr").layers.size(), 2u);
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"out.exr"});

  WriteExr(dir.path() / "again.exr", written);
  EXPECT_EQ(ReadBytes(path), ReadBytes(dir.path() / "again.exr"));
}

TEST(Exr, RejectsBadLayers) {
  ScratchDir dir;
  Image image(2, 2);
  image.layers = {{"count", {1, 2, 3}}};
  EXPECT_NE(ErrorOf([&] { WriteExr(dir.path() / "x.exr", image); }).find("has 3 values"),
            std::string::npos);
  image.layers = {{"G", {1, 2, 3, 4}}};
  EXPECT_NE(ErrorOf([&] { WriteExr(dir.path() / "x.exr", image); }).find("\"G\""),
            std::string::npos);
  image.layers = {{"n", {1, 2, 3, 4}}, {"n", {1, 2, 3, 4}}};
  EXPECT_NE(ErrorOf([&] { WriteExr(dir.path() / "x.exr", image); }).find("\"n\""),
            std::string::npos);
  EXPECT_TRUE(dir.Entries().empty());
}

TEST(ImageWriting, MissingFolderThrowsAndLeavesNothing) {
  ScratchDir dir;
  const fs::path path = dir.path() / "no-such-folder" / "out.png";
  for (const auto& write : {WritePng, WriteExr}) {
    const std::string message = ErrorOf([&] { write(path, TestImage(4, 4)); });
    EXPECT_EQ(message.rfind("cannot write " + path.string() + ": ", 0), 0u) << message;
    EXPECT_NE(message.find("does not exist"), std::string::npos) << message;
  }
  const std::string message = ErrorOf([&] { CheckWritable(path); });
  EXPECT_NE(message.find(path.string()), std::string::npos) << message;
  EXPECT_FALSE(fs::exists(path.parent_path()));
  EXPECT_TRUE(dir.Entries().empty());
}

TEST(ImageWriting, AFolderInTheWayIsRefusedAndLeftAlone) {
  ScratchDir dir;
  // A non-empty folder where the file should go.
  const fs::path path = dir.path() / "taken.png";
  fs::create_directories(path / "inside");
  const std::string message = ErrorOf([&] { WritePng(path, TestImage(4, 4)); });
  EXPECT_NE(message.find(path.string()), std::string::npos) << message;
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"taken.png"});
}

TEST(ImageWriting, EmptyImagesAreRejected) {
  ScratchDir dir;
  for (const auto& write : {WritePng, WriteExr}) {
    const std::string message = ErrorOf([&] { write(dir.path() / "empty.img", Image(0, 5)); });
    EXPECT_NE(message.find("0x5"), std::string::npos) << message;
  }
  EXPECT_TRUE(dir.Entries().empty());
}

TEST(ImageWriting, CheckWritable) {
  ScratchDir dir;
  EXPECT_NO_THROW(CheckWritable(dir.path() / "fine.exr"));
  EXPECT_TRUE(dir.Entries().empty());
  const std::string message = ErrorOf([&] { CheckWritable(dir.path()); });
  EXPECT_NE(message.find(dir.path().string()), std::string::npos) << message;
  if (::geteuid() != 0) {  // root may write anywhere
    fs::permissions(dir.path(), fs::perms::owner_read | fs::perms::owner_exec);
    const std::string denied = ErrorOf([&] { CheckWritable(dir.path() / "denied.png"); });
    EXPECT_NE(denied.find("denied.png"), std::string::npos) << denied;
    fs::permissions(dir.path(), fs::perms::owner_all);
  }
}

TEST(ImageReading, ErrorsNameTheFile) {
  ScratchDir dir;
  const fs::path missing = dir.path() / "missing.png";
  EXPECT_NE(ErrorOf([&] { ReadPng(missing); }).find(missing.string()), std::string::npos);
  EXPECT_NE(ErrorOf([&] { ReadExr(dir.path() / "missing.exr"); }).find("missing.exr"),
            std::string::npos);
  const fs::path garbage = dir.path() / "garbage.png";
  std::ofstream(garbage) << "this is not an image";
  EXPECT_NE(ErrorOf([&] { ReadPng(garbage); }).find(garbage.string()), std::string::npos);
  const fs::path garbage_exr = dir.path() / "garbage.exr";
  std::ofstream(garbage_exr) << "this is not an image either";
  EXPECT_NE(ErrorOf([&] { ReadExr(garbage_exr); }).find(garbage_exr.string()), std::string::npos);
  // A PNG cut short.
  WritePng(dir.path() / "whole.png", TestImage(32, 32));
  const std::string bytes = ReadBytes(dir.path() / "whole.png");
  const fs::path truncated = dir.path() / "truncated.png";
  std::ofstream(truncated, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  EXPECT_NE(ErrorOf([&] { ReadPng(truncated); }).find(truncated.string()), std::string::npos);
  EXPECT_NE(ErrorOf([&] { ReadImage(dir.path() / "picture.jpg"); }).find("picture.jpg"),
            std::string::npos);
}

}  // namespace
}  // namespace adaptrace
