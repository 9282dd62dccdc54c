// Image error metrics: relMSE, RMSE, PSNR and SSIM (see metrics.h for the definitions).

#include <adaptrace/report/metrics.h>
#include <adaptrace/util/errors.h>
#include <adaptrace/util/image_io.h>
#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace adaptrace {

namespace {

void CheckSameSize(const Image& image, const Image& reference) {
  if (image.width != reference.width || image.height != reference.height) {
    throw InputError(fmt::format("image sizes differ: {}x{} against a {}x{} reference", image.width,
                                 image.height, reference.width, reference.height));
  }
}

size_t PixelCount(const Image& image) {
  return static_cast<size_t>(image.width) * static_cast<size_t>(image.height);
}

// Sum over pixels and channels of f(x, r), in double.
template <typename F>
double SumOverChannels(const Image& image, const Image& reference, F f) {
  double sum = 0;
  const size_t n = PixelCount(image);
  for (size_t i = 0; i < n; ++i) {
    const Rgb& x = image.pixels[i];
    const Rgb& r = reference.pixels[i];
    sum += f(static_cast<double>(x.x), static_cast<double>(r.x));
    sum += f(static_cast<double>(x.y), static_cast<double>(r.y));
    sum += f(static_cast<double>(x.z), static_cast<double>(r.z));
  }
  return sum;
}

// The 8-bit sRGB codes WritePng would store, three per pixel.
std::vector<uint8_t> Codes8(const Image& image) {
  const size_t n = PixelCount(image);
  std::vector<uint8_t> codes(3 * n);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4096), [&](const auto& range) {
    for (size_t i = range.begin(); i < range.end(); ++i) {
      const Rgb& c = image.pixels[i];
      codes[3 * i + 0] = ToSrgb8(c.x);
      codes[3 * i + 1] = ToSrgb8(c.y);
      codes[3 * i + 2] = ToSrgb8(c.z);
    }
  });
  return codes;
}

double PsnrOfCodes(const std::vector<uint8_t>& x, const std::vector<uint8_t>& r) {
  // Integer sum of squared code differences: exact, so identical codes give exactly 0.
  uint64_t sum = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    const int d = int{x[i]} - int{r[i]};
    sum += static_cast<uint64_t>(d * d);
  }
  if (sum == 0) return std::numeric_limits<double>::infinity();
  const double mse = static_cast<double>(sum) / static_cast<double>(x.size());
  return 10.0 * std::log10(255.0 * 255.0 / mse);
}

// Rec. 709 luminance of 8-bit codes, as doubles in [0, 255].
std::vector<double> Luma(const std::vector<uint8_t>& codes) {
  std::vector<double> luma(codes.size() / 3);
  for (size_t i = 0; i < luma.size(); ++i)
    luma[i] = 0.2126 * codes[3 * i] + 0.7152 * codes[3 * i + 1] + 0.0722 * codes[3 * i + 2];
  return luma;
}

constexpr int kSsimWindow = 11;
constexpr double kSsimSigma = 1.5;

// The 1-D SSIM weights along an axis of `extent` pixels: the 11-tap Gaussian (sigma 1.5)
// when the axis holds a full window, otherwise the Gaussian truncated to the whole axis
// (centred on its middle). Normalised to sum to 1, so their outer product is the
// normalised 2-D window.
std::vector<double> SsimWeights(int extent) {
  const int taps = std::min(extent, kSsimWindow);
  const double centre = (taps - 1) / 2.0;
  std::vector<double> weights(taps);
  double sum = 0;
  for (int i = 0; i < taps; ++i) {
    const double d = i - centre;
    weights[i] = std::exp(-d * d / (2 * kSsimSigma * kSsimSigma));
    sum += weights[i];
  }
  for (double& w : weights) w /= sum;
  return weights;
}

// The five window moments SSIM needs, summed with the window weights.
struct Moments {
  double x = 0, y = 0, xx = 0, yy = 0, xy = 0;
};

// Window positions: along an axis of at least 11 pixels, every placement of the 11-pixel
// window fully inside the image (extent - 10 of them); along a shorter axis the window is the
// whole axis (one position) with the Gaussian truncated to it and renormalised. An image
// smaller than 11 x 11 in both directions is therefore a single window covering all of it.
//
// The filtering is separable: within a band of output rows, each image row is filtered
// horizontally into a ring holding the last (up to) 11 rows, and every output row combines
// those vertically, so memory stays O(width) per band. Bands run in parallel; per-row sums
// are added up in row order, so the result does not depend on the thread count.
double SsimOfCodes(const std::vector<uint8_t>& image_codes,
                   const std::vector<uint8_t>& reference_codes, int width, int height) {
  if (width <= 0 || height <= 0) return 1;
  const std::vector<double> x = Luma(image_codes);
  const std::vector<double> y = Luma(reference_codes);
  const std::vector<double> wx = SsimWeights(width);
  const std::vector<double> wy = SsimWeights(height);
  const int taps_x = static_cast<int>(wx.size());
  const int taps_y = static_cast<int>(wy.size());
  const int out_width = width - taps_x + 1;
  const int out_height = height - taps_y + 1;

  constexpr double c1 = (0.01 * 255) * (0.01 * 255);
  constexpr double c2 = (0.03 * 255) * (0.03 * 255);

  std::vector<double> row_totals(out_height);
  constexpr int kBandRows = 64;
  tbb::parallel_for(tbb::blocked_range<int>(0, out_height, kBandRows), [&](const auto& band) {
    // ring[slot * out_width + i]: horizontally filtered moments of image row r in slot
    // r % taps_y.
    std::vector<Moments> ring(static_cast<size_t>(taps_y) * out_width);
    const auto filter_row = [&](int row) {
      Moments* out = &ring[static_cast<size_t>(row % taps_y) * out_width];
      const double* xr = &x[static_cast<size_t>(row) * width];
      const double* yr = &y[static_cast<size_t>(row) * width];
      for (int i = 0; i < out_width; ++i) {
        Moments m;
        for (int k = 0; k < taps_x; ++k) {
          const double w = wx[k];
          const double a = xr[i + k];
          const double b = yr[i + k];
          m.x += w * a;
          m.y += w * b;
          m.xx += w * a * a;
          m.yy += w * b * b;
          m.xy += w * a * b;
        }
        out[i] = m;
      }
    };
    for (int row = band.begin(); row < band.begin() + taps_y - 1; ++row) filter_row(row);
    for (int top = band.begin(); top < band.end(); ++top) {
      filter_row(top + taps_y - 1);
      double row_total = 0;
      for (int i = 0; i < out_width; ++i) {
        Moments m;
        for (int k = 0; k < taps_y; ++k) {
          const Moments& h = ring[static_cast<size_t>((top + k) % taps_y) * out_width + i];
          const double w = wy[k];
          m.x += w * h.x;
          m.y += w * h.y;
          m.xx += w * h.xx;
          m.yy += w * h.yy;
          m.xy += w * h.xy;
        }
        const double var_x = m.xx - m.x * m.x;
        const double var_y = m.yy - m.y * m.y;
        const double cov = m.xy - m.x * m.y;
        row_total += ((2 * m.x * m.y + c1) * (2 * cov + c2)) /
                     ((m.x * m.x + m.y * m.y + c1) * (var_x + var_y + c2));
      }
      row_totals[top] = row_total;
    }
  });
  double total = 0;
  for (double t : row_totals) total += t;
  return total / (static_cast<double>(out_width) * static_cast<double>(out_height));
}

}  // namespace

double RelativeMse(const Image& image, const Image& reference) {
  CheckSameSize(image, reference);
  const size_t n = PixelCount(image);
  if (n == 0) return 0;
  const double sum = SumOverChannels(image, reference, [](double x, double r) {
    const double d = x - r;
    return d * d / (r * r + 0.01);
  });
  return sum / (3.0 * static_cast<double>(n));
}

double Rmse(const Image& image, const Image& reference) {
  CheckSameSize(image, reference);
  const size_t n = PixelCount(image);
  if (n == 0) return 0;
  const double sum = SumOverChannels(image, reference, [](double x, double r) {
    const double d = x - r;
    return d * d;
  });
  return std::sqrt(sum / (3.0 * static_cast<double>(n)));
}

double Psnr(const Image& image, const Image& reference) {
  CheckSameSize(image, reference);
  return PsnrOfCodes(Codes8(image), Codes8(reference));
}

double Ssim(const Image& image, const Image& reference) {
  CheckSameSize(image, reference);
  return SsimOfCodes(Codes8(image), Codes8(reference), image.width, image.height);
}

ImageErrors CompareImages(const Image& image, const Image& reference) {
  CheckSameSize(image, reference);
  ImageErrors errors;
  errors.rel_mse = RelativeMse(image, reference);
  errors.rmse = Rmse(image, reference);
  // PSNR and SSIM share one conversion to 8-bit codes.
  const std::vector<uint8_t> image_codes = Codes8(image);
  const std::vector<uint8_t> reference_codes = Codes8(reference);
  errors.psnr = PsnrOfCodes(image_codes, reference_codes);
  errors.ssim = SsimOfCodes(image_codes, reference_codes, image.width, image.height);
  return errors;
}

}  // namespace adaptrace
