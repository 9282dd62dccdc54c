#include <adaptrace/report/metrics.h>
#include <adaptrace/util/errors.h>
#include <adaptrace/util/image_io.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.h"

namespace adaptrace {
namespace {

namespace fs = std::filesystem;

constexpr double kC1 = (0.01 * 255) * (0.01 * 255);
constexpr double kC2 = (0.03 * 255) * (0.03 * 255);

// An image whose pixels encode to the given 8-bit sRGB codes: code(x, y, channel).
Image FromCodes(int width, int height, const std::function<int(int, int, int)>& code) {
  Image image(width, height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      float v[3];
      for (int c = 0; c < 3; ++c) {
        const int k = code(x, y, c);
        v[c] = SrgbToLinear(static_cast<float>(k) / 255.0f);
        EXPECT_EQ(ToSrgb8(v[c]), k) << "code " << k << " does not round-trip";
      }
      image.at(x, y) = Rgb(v[0], v[1], v[2]);
    }
  }
  return image;
}

Image Flat(int width, int height, int code) {
  return FromCodes(width, height, [code](int, int, int) { return code; });
}

// Random codes in [lo, hi], the same for a given seed.
Image RandomCodes(int width, int height, uint32_t seed, int lo = 0, int hi = 255) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> dist(lo, hi);
  std::vector<int> codes(static_cast<size_t>(width) * height * 3);
  for (int& c : codes) c = dist(rng);
  return FromCodes(width, height, [&](int x, int y, int c) {
    return codes[(static_cast<size_t>(y) * width + x) * 3 + c];
  });
}

// `base` plus `amplitude` times a fixed random pattern in [-1, 1] per code, clamped.
Image WithNoise(const Image& base, double amplitude, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> dist(-1.0, 1.0);
  std::vector<double> pattern(base.pixels.size() * 3);
  for (double& p : pattern) p = dist(rng);
  return FromCodes(base.width, base.height, [&](int x, int y, int c) {
    const size_t i = static_cast<size_t>(y) * base.width + x;
    const int code = ToSrgb8(base.pixels[i][c]);
    const int noisy = static_cast<int>(std::lround(code + amplitude * pattern[i * 3 + c]));
    return std::clamp(noisy, 0, 255);
  });
}

// ---------------------------------------------------------------------------------------
// A straightforward SSIM: for every window position, the full 2-D weighted sums with the
// two-pass variance. Same window rules as metrics.cpp: 11 taps with sigma 1.5 along an axis
// of at least 11 pixels, else the whole axis with the Gaussian truncated (centred on the
// middle) and renormalised.

std::vector<double> ReferenceLuma(const Image& image) {
  std::vector<double> y;
  for (const Rgb& p : image.pixels)
    y.push_back(0.2126 * ToSrgb8(p.x) + 0.7152 * ToSrgb8(p.y) + 0.0722 * ToSrgb8(p.z));
  return y;
}

double ReferenceSsim(const Image& a, const Image& b) {
  const int w = a.width, h = a.height;
  const std::vector<double> x = ReferenceLuma(a), y = ReferenceLuma(b);
  const int tw = std::min(w, 11), th = std::min(h, 11);
  std::vector<double> weight(static_cast<size_t>(tw) * th);
  double weight_sum = 0;
  for (int j = 0; j < th; ++j) {
    for (int i = 0; i < tw; ++i) {
      const double dx = i - (tw - 1) / 2.0, dy = j - (th - 1) / 2.0;
      weight[j * tw + i] = std::exp(-(dx * dx + dy * dy) / (2 * 1.5 * 1.5));
      weight_sum += weight[j * tw + i];
    }
  }
  for (double& v : weight) v /= weight_sum;

  double total = 0;
  int windows = 0;
  for (int top = 0; top + th <= h; ++top) {
    for (int left = 0; left + tw <= w; ++left) {
      double mx = 0, my = 0;
      for (int j = 0; j < th; ++j) {
        for (int i = 0; i < tw; ++i) {
          const size_t p = static_cast<size_t>(top + j) * w + left + i;
          mx += weight[j * tw + i] * x[p];
          my += weight[j * tw + i] * y[p];
        }
      }
      double vx = 0, vy = 0, cxy = 0;
      for (int j = 0; j < th; ++j) {
        for (int i = 0; i < tw; ++i) {
          const size_t p = static_cast<size_t>(top + j) * w + left + i;
          const double g = weight[j * tw + i];
          vx += g * (x[p] - mx) * (x[p] - mx);
          vy += g * (y[p] - my) * (y[p] - my);
          cxy += g * (x[p] - mx) * (y[p] - my);
        }
      }
      total +=
          ((2 * mx * my + kC1) * (2 * cxy + kC2)) / ((mx * mx + my * my + kC1) * (vx + vy + kC2));
      ++windows;
    }
  }
  return total / windows;
}

// ---------------------------------------------------------------------------------------

TEST(MetricsTest, RelativeMseOfTwoPixels) {
  Image reference(2, 1), image(2, 1);
  reference.at(0, 0) = Rgb(0.5f, 0.25f, 0.0f);
  reference.at(1, 0) = Rgb(1.0f, 0.0f, 0.5f);
  image.at(0, 0) = Rgb(0.75f, 0.25f, 0.5f);
  image.at(1, 0) = Rgb(0.5f, 0.5f, 0.5f);
  // Per channel (x - r)^2 / (r^2 + 0.01):
  //   pixel 0: R 0.25^2 / (0.25 + 0.01) = 0.0625 / 0.26, G 0, B 0.5^2 / (0 + 0.01) = 25
  //   pixel 1: R 0.5^2 / (1 + 0.01) = 0.25 / 1.01,  G 0.25 / 0.01 = 25,  B 0
  // mean over the 6 values = (0.0625 / 0.26 + 25 + 0.25 / 1.01 + 25) / 6 = 8.41465...
  const double expected = (0.0625 / 0.26 + 25.0 + 0.25 / 1.01 + 25.0) / 6.0;
  EXPECT_NEAR(RelativeMse(image, reference), expected, 1e-12 * expected);
  EXPECT_NEAR(expected, 8.414651561, 1e-8);
  EXPECT_EQ(RelativeMse(reference, reference), 0.0);
}

TEST(MetricsTest, RmseOfTwoPixels) {
  Image reference(2, 1), image(2, 1);
  reference.at(0, 0) = Rgb(0.5f, 0.25f, 0.0f);
  reference.at(1, 0) = Rgb(1.0f, 0.0f, 0.5f);
  image.at(0, 0) = Rgb(0.75f, 0.25f, 0.5f);
  image.at(1, 0) = Rgb(0.5f, 0.5f, 0.5f);
  // Squared differences: 0.0625, 0, 0.25 | 0.25, 0.25, 0 -> sum 0.8125, mean 0.8125 / 6.
  const double expected = std::sqrt(0.8125 / 6.0);
  EXPECT_NEAR(Rmse(image, reference), expected, 1e-12);
  EXPECT_NEAR(expected, 0.3679900360, 1e-9);
  // Symmetric, unlike relMSE.
  EXPECT_NEAR(Rmse(reference, image), expected, 1e-12);
}

TEST(MetricsTest, PsnrOfOneCodeOffInOneChannel) {
  const int w = 5, h = 4;
  const Image reference = Flat(w, h, 100);
  const Image image =
      FromCodes(w, h, [](int x, int y, int c) { return (x == 3 && y == 2 && c == 1) ? 101 : 100; });
  // MSE = 1 / (3 W H) on the codes, so PSNR = 10 log10(255^2 * 3 W H) = 10 log10(3901500).
  const double expected = 10.0 * std::log10(255.0 * 255.0 * 3.0 * w * h);
  EXPECT_NEAR(Psnr(image, reference), expected, 1e-10);
  EXPECT_NEAR(expected, 65.9123, 1e-4);
}

TEST(MetricsTest, PsnrUsesTheEightBitCodes) {
  // Different linear values that encode to the same codes are identical for PSNR.
  Image a(3, 2), b(3, 2);
  for (Rgb& p : a.pixels) p = Rgb(0.2f);
  for (Rgb& p : b.pixels) p = Rgb(0.2001f);
  ASSERT_EQ(ToSrgb8(0.2f), ToSrgb8(0.2001f));
  EXPECT_EQ(Psnr(a, b), std::numeric_limits<double>::infinity());
  EXPECT_GT(Rmse(a, b), 0.0);
  // Out-of-range values clamp as in WritePng.
  for (Rgb& p : a.pixels) p = Rgb(1.0f);
  for (Rgb& p : b.pixels) p = Rgb(7.5f);
  EXPECT_EQ(Psnr(a, b), std::numeric_limits<double>::infinity());
}

TEST(MetricsTest, IdenticalImages) {
  const Image image = RandomCodes(16, 16, 1);
  EXPECT_EQ(RelativeMse(image, image), 0.0);
  EXPECT_EQ(Rmse(image, image), 0.0);
  EXPECT_EQ(Psnr(image, image), std::numeric_limits<double>::infinity());
  EXPECT_DOUBLE_EQ(Ssim(image, image), 1.0);
  const ImageErrors errors = CompareImages(image, image);
  EXPECT_EQ(errors.rel_mse, 0.0);
  EXPECT_EQ(errors.rmse, 0.0);
  EXPECT_TRUE(std::isinf(errors.psnr) && errors.psnr > 0);
  EXPECT_DOUBLE_EQ(errors.ssim, 1.0);
}

TEST(MetricsTest, SsimOfFlatImagesIsTheLuminanceTerm) {
  // Flat images have zero variance and covariance, so the contrast-structure factor is
  // C2 / C2 = 1 and SSIM is (2 a b + C1) / (a^2 + b^2 + C1) in every window.
  for (const auto& [a, b] : std::vector<std::pair<int, int>>{{100, 130}, {10, 250}, {0, 1}}) {
    const Image x = Flat(20, 15, a), y = Flat(20, 15, b);
    const double expected = (2.0 * a * b + kC1) / (1.0 * a * a + 1.0 * b * b + kC1);
    EXPECT_NEAR(Ssim(x, y), expected, 1e-12) << a << " vs " << b;
  }
  // 100 vs 130 by hand: C1 = 2.55^2 = 6.5025, (26000 + 6.5025) / (10000 + 16900 + 6.5025).
  EXPECT_NEAR(Ssim(Flat(20, 15, 100), Flat(20, 15, 130)), 26006.5025 / 26906.5025, 1e-12);
}

TEST(MetricsTest, SsimIsSymmetricAndAtMostOne) {
  const Image a = RandomCodes(24, 19, 2);
  const Image b = WithNoise(a, 30, 3);
  const double ab = Ssim(a, b);
  EXPECT_NEAR(ab, Ssim(b, a), 1e-12);
  EXPECT_LE(ab, 1.0);
  EXPECT_LT(ab, 0.999);
  const Image c = RandomCodes(24, 19, 4);
  EXPECT_LE(Ssim(a, c), 1.0);
  EXPECT_NEAR(Ssim(a, c), Ssim(c, a), 1e-12);
}

TEST(MetricsTest, SsimDecreasesWithNoise) {
  // A smooth gradient, so the noise dominates the structure as it grows.
  const Image base = FromCodes(32, 32, [](int x, int y, int c) { return 60 + 2 * x + y + c; });
  double previous = Ssim(base, base);
  EXPECT_DOUBLE_EQ(previous, 1.0);
  for (double amplitude : {2.0, 8.0, 20.0, 50.0}) {
    const double ssim = Ssim(WithNoise(base, amplitude, 5), base);
    EXPECT_LT(ssim, previous) << "amplitude " << amplitude;
    previous = ssim;
  }
  EXPECT_LT(previous, 0.5);
}

TEST(MetricsTest, SsimMatchesAStraightforwardImplementation) {
  struct Case {
    int width, height;
  };
  // Square, non-square (catches swapped axes), and the truncated-window cases: smaller than
  // 11 in one or both directions.
  for (const Case& size : {Case{16, 16}, Case{23, 17}, Case{11, 11}, Case{30, 6}, Case{5, 14},
                           Case{7, 5}, Case{1, 1}}) {
    const Image a = RandomCodes(size.width, size.height, 10 + size.width);
    const Image noisy = WithNoise(a, 40, 20 + size.height);
    const Image other = RandomCodes(size.width, size.height, 30 + size.height);
    EXPECT_NEAR(Ssim(noisy, a), ReferenceSsim(noisy, a), 1e-12) << size.width << "x" << size.height;
    EXPECT_NEAR(Ssim(other, a), ReferenceSsim(other, a), 1e-12) << size.width << "x" << size.height;
  }
}

TEST(MetricsTest, SsimOfASmallImageIsOneTruncatedWindow) {
  // 3 x 1: one window, weights exp(-1/4.5), 1, exp(-1/4.5) normalised.
  const Image a = FromCodes(3, 1, [](int x, int, int) { return 50 * (x + 1); });  // 50 100 150
  const Image b = Flat(3, 1, 100);
  const double e = std::exp(-1.0 / 4.5);
  const double w0 = e / (1 + 2 * e), w1 = 1 / (1 + 2 * e);
  const double mx = w0 * 50 + w1 * 100 + w0 * 150;  // = 100
  const double vx = w0 * 50 * 50 + w0 * 50 * 50;    // deviations -50, 0, +50
  const double expected =
      ((2 * mx * 100 + kC1) * (0 + kC2)) / ((mx * mx + 100 * 100 + kC1) * (vx + 0 + kC2));
  EXPECT_NEAR(Ssim(a, b), expected, 1e-12);
}

TEST(MetricsTest, CompareImagesGivesAllFour) {
  const Image a = RandomCodes(13, 12, 7);
  const Image b = WithNoise(a, 10, 8);
  const ImageErrors errors = CompareImages(b, a);
  EXPECT_EQ(errors.rel_mse, RelativeMse(b, a));
  EXPECT_EQ(errors.rmse, Rmse(b, a));
  EXPECT_EQ(errors.psnr, Psnr(b, a));
  EXPECT_EQ(errors.ssim, Ssim(b, a));
  EXPECT_GT(errors.rel_mse, 0);
  EXPECT_TRUE(std::isfinite(errors.psnr));
}

TEST(MetricsTest, SizeMismatchThrows) {
  const Image a(4, 3), b(3, 4);
  EXPECT_THROW(RelativeMse(a, b), InputError);
  EXPECT_THROW(Rmse(a, b), InputError);
  EXPECT_THROW(Psnr(a, b), InputError);
  EXPECT_THROW(Ssim(a, b), InputError);
  try {
    CompareImages(a, b);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("4x3"), std::string::npos) << message;
    EXPECT_NE(message.find("3x4"), std::string::npos) << message;
  }
}

// ---------------------------------------------------------------------------------------
// The `adaptrace diff` command, run as a real process.

struct CliResult {
  int status = -1;
  std::string out, err;
};

class DiffCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(ADAPTRACE_TEST_OUTPUT) / "metrics_test" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }

  CliResult Run(const std::string& arguments) const {
    const testing::CliRun run = testing::RunCli(arguments, dir_);
    return {run.exit_code, run.out, run.err};
  }

  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

// "name value" lines -> values, in order.
std::vector<std::pair<std::string, std::string>> ParseLines(const std::string& text) {
  std::vector<std::pair<std::string, std::string>> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const size_t space = line.find(' ');
    lines.emplace_back(line.substr(0, space),
                       space == std::string::npos ? "" : line.substr(space + 1));
  }
  return lines;
}

TEST_F(DiffCommandTest, PrintsOneLinePerMetric) {
  const int w = 8, h = 6;
  const Image reference = RandomCodes(w, h, 40, 20, 230);
  const Image image = FromCodes(w, h, [&](int x, int y, int c) {
    const int code = ToSrgb8(reference.at(x, y)[c]);
    return (x == 2 && y == 4 && c == 0) ? code + 1 : code;
  });
  WritePng(Path("a.png"), image);
  WritePng(Path("b.png"), reference);

  const CliResult result = Run("diff '" + Path("a.png") + "' '" + Path("b.png") + "'");
  ASSERT_EQ(result.status, 0) << result.err;
  EXPECT_EQ(result.err, "");
  const auto lines = ParseLines(result.out);
  ASSERT_EQ(lines.size(), 4u) << result.out;
  EXPECT_EQ(lines[0].first, "relmse");
  EXPECT_EQ(lines[1].first, "rmse");
  EXPECT_EQ(lines[2].first, "psnr");
  EXPECT_EQ(lines[3].first, "ssim");

  // The printed values read back exactly as the library computes them from the files.
  const ImageErrors expected = CompareImages(ReadPng(Path("a.png")), ReadPng(Path("b.png")));
  EXPECT_EQ(std::stod(lines[0].second), expected.rel_mse);
  EXPECT_EQ(std::stod(lines[1].second), expected.rmse);
  EXPECT_EQ(std::stod(lines[2].second), expected.psnr);
  EXPECT_EQ(std::stod(lines[3].second), expected.ssim);
  EXPECT_NEAR(std::stod(lines[2].second), 10.0 * std::log10(255.0 * 255.0 * 3.0 * w * h), 1e-9);
  EXPECT_GT(std::stod(lines[0].second), 0);
  EXPECT_LT(std::stod(lines[3].second), 1);

  const CliResult json = Run("diff --json '" + Path("a.png") + "' '" + Path("b.png") + "'");
  ASSERT_EQ(json.status, 0) << json.err;
  EXPECT_EQ(json.out, "{\"relmse\":" + lines[0].second + ",\"rmse\":" + lines[1].second +
                          ",\"psnr\":" + lines[2].second + ",\"ssim\":" + lines[3].second + "}\n");
}

TEST_F(DiffCommandTest, IdenticalImagesGiveInfinitePsnr) {
  const Image image = RandomCodes(5, 7, 41);
  WritePng(Path("a.png"), image);
  WritePng(Path("b.png"), image);
  const CliResult result = Run("diff '" + Path("a.png") + "' '" + Path("b.png") + "'");
  ASSERT_EQ(result.status, 0) << result.err;
  EXPECT_EQ(result.out, "relmse 0\nrmse 0\npsnr inf\nssim 1\n");
  const CliResult json = Run("diff '" + Path("a.png") + "' '" + Path("b.png") + "' --json");
  ASSERT_EQ(json.status, 0) << json.err;
  EXPECT_EQ(json.out, "{\"relmse\":0,\"rmse\":0,\"psnr\":null,\"ssim\":1}\n");
}

TEST_F(DiffCommandTest, ComparesExrWithPng) {
  const Image image = RandomCodes(6, 6, 42);
  WritePng(Path("a.png"), image);
  WriteExr(Path("a.exr"), ReadPng(Path("a.png")));
  const CliResult result = Run("diff '" + Path("a.exr") + "' '" + Path("a.png") + "'");
  ASSERT_EQ(result.status, 0) << result.err;
  EXPECT_EQ(result.out, "relmse 0\nrmse 0\npsnr inf\nssim 1\n");
}

TEST_F(DiffCommandTest, SizeMismatchExitsWithOne) {
  WritePng(Path("small.png"), Flat(4, 3, 10));
  WritePng(Path("large.png"), Flat(5, 3, 10));
  const CliResult result = Run("diff '" + Path("small.png") + "' '" + Path("large.png") + "'");
  EXPECT_EQ(result.status, 1);
  EXPECT_EQ(result.out, "");
  EXPECT_NE(result.err.find("small.png"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("large.png"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("4x3"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("5x3"), std::string::npos) << result.err;
}

TEST_F(DiffCommandTest, UnreadableFileExitsWithOne) {
  WritePng(Path("a.png"), Flat(4, 3, 10));
  const CliResult missing = Run("diff '" + Path("a.png") + "' '" + Path("missing.png") + "'");
  EXPECT_EQ(missing.status, 1);
  EXPECT_EQ(missing.out, "");
  EXPECT_NE(missing.err.find("missing.png"), std::string::npos) << missing.err;

  std::ofstream(Path("garbage.png")) << "not a png";
  const CliResult garbage = Run("diff '" + Path("garbage.png") + "' '" + Path("a.png") + "'");
  EXPECT_EQ(garbage.status, 1);
  EXPECT_NE(garbage.err.find("garbage.png"), std::string::npos) << garbage.err;
}

TEST_F(DiffCommandTest, HelpHasExamples) {
  const CliResult result = Run("diff --help");
  EXPECT_EQ(result.status, 0);
  EXPECT_NE(result.out.find("Examples:"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("--json"), std::string::npos) << result.out;
}

}  // namespace
}  // namespace adaptrace
