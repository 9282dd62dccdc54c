#pragma once
// Image error against a reference, as the compare report and `adaptrace diff` print them.
//
//   relMSE  mean over pixels and channels of (x - r)^2 / (r^2 + 0.01), linear values
//   RMSE    sqrt of the mean over pixels and channels of (x - r)^2, linear values
//   PSNR    10 log10(255^2 / MSE) on the 8-bit sRGB images (as WritePng stores them);
//           infinite when they are identical
//   SSIM    Wang et al. 2004 on luminance of the 8-bit sRGB images (Rec. 709 weights),
//           Gaussian window 11 x 11 with sigma 1.5, K1 = 0.01, K2 = 0.03, L = 255, mean
//           over all window positions that fit inside the image

#include <adaptrace/util/image.h>

namespace adaptrace {

struct ImageErrors {
  double rel_mse = 0;
  double rmse = 0;
  double psnr = 0;
  double ssim = 1;
};

double RelativeMse(const Image& image, const Image& reference);
double Rmse(const Image& image, const Image& reference);
double Psnr(const Image& image, const Image& reference);
double Ssim(const Image& image, const Image& reference);

// All four. Throws InputError when the sizes differ.
ImageErrors CompareImages(const Image& image, const Image& reference);

}  // namespace adaptrace
