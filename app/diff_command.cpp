// adaptrace diff IMAGE REFERENCE [--json]

#include <adaptrace/report/metrics.h>
#include <adaptrace/util/errors.h>
#include <adaptrace/util/image_io.h>
#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <string>

#include "commands.h"

namespace adaptrace::cli {

namespace {

struct DiffArguments {
  std::string image;
  std::string reference;
  bool json = false;
};

// Shortest text that reads back as the same double; "inf" / "nan" when not finite.
std::string FormatValue(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return fmt::format("{}", value);
}

// JSON has no infinity or NaN: those are written as null.
std::string FormatJsonValue(double value) {
  if (!std::isfinite(value)) return "null";
  return fmt::format("{}", value);
}

void RunDiff(const DiffArguments& args) {
  const Image image = ReadImage(args.image);
  const Image reference = ReadImage(args.reference);
  if (image.width != reference.width || image.height != reference.height) {
    throw InputError(fmt::format("{} is {}x{} but {} is {}x{}: diff needs images of the same size",
                                 args.image, image.width, image.height, args.reference,
                                 reference.width, reference.height));
  }
  const ImageErrors errors = CompareImages(image, reference);
  if (args.json) {
    fmt::print("{{\"relmse\":{},\"rmse\":{},\"psnr\":{},\"ssim\":{}}}\n",
               FormatJsonValue(errors.rel_mse), FormatJsonValue(errors.rmse),
               FormatJsonValue(errors.psnr), FormatJsonValue(errors.ssim));
  } else {
    fmt::print("relmse {}\nrmse {}\npsnr {}\nssim {}\n", FormatValue(errors.rel_mse),
               FormatValue(errors.rmse), FormatValue(errors.psnr), FormatValue(errors.ssim));
  }
}

}  // namespace

Command AddDiffCommand(CLI::App& app) {
  CLI::App* diff = app.add_subcommand(
      "diff", "Print the error of an image against a reference (relMSE, RMSE, PSNR, SSIM)");
  auto args = std::make_shared<DiffArguments>();
  diff->add_option("image", args->image, "The image to measure (.png or .exr)")->required();
  diff->add_option("reference", args->reference, "The reference image (.png or .exr)")->required();
  diff->add_flag("--json", args->json, "Print one JSON object instead of one line per metric");
  diff->footer(
      "Metrics (both images must have the same size):\n"
      "  relmse  mean of (x - r)^2 / (r^2 + 0.01) over pixels and channels, linear values\n"
      "  rmse    root mean squared error over pixels and channels, linear values\n"
      "  psnr    10 log10(255^2 / MSE) on the 8-bit sRGB codes, in dB; inf when they are\n"
      "          identical (null in --json, since JSON has no infinity)\n"
      "  ssim    mean SSIM (Wang et al. 2004) of the 8-bit sRGB luminance, 11x11 Gaussian\n"
      "          window with sigma 1.5\n"
      "Values are printed with enough digits to read back exactly. PNG images are decoded\n"
      "to linear values; EXR images are used as stored.\n"
      "\n"
      "Output:\n"
      "  relmse 0.00123\n"
      "  rmse 0.0187\n"
      "  psnr 38.4\n"
      "  ssim 0.981\n"
      "With --json: {\"relmse\":0.00123,\"rmse\":0.0187,\"psnr\":38.4,\"ssim\":0.981}\n"
      "Exit status 0, or 1 when a file cannot be read or the sizes differ.\n"
      "\n"
      "Examples:\n"
      "  adaptrace diff render.png reference.exr\n"
      "  adaptrace diff --json sqm.exr reference.exr > errors.json\n"
      "  adaptrace diff a.png b.png | awk '$1 == \"ssim\" {print $2}'");
  return {diff, [=] { RunDiff(*args); }};
}

}  // namespace adaptrace::cli
