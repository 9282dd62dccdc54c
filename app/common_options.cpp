#include "common_options.h"

#include <adaptrace/render/film.h>
#include <adaptrace/render/renderer.h>
#include <adaptrace/util/errors.h>
#include <fmt/format.h>

#include <charconv>

namespace adaptrace::cli {

CLI::Option* AddSeedOption(CLI::App* command, std::string& seed, const std::string& description) {
  seed = "0";
  return command->add_option("--seed", seed, description + ", 0 to 2^64 - 1")
      ->type_name("UINT64")
      ->capture_default_str();
}

uint64_t ParseSeed(const std::string& text) {
  uint64_t seed = 0;
  // from_chars takes no sign, so "-1" and "+1" fail here rather than wrapping around.
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), seed);
  if (text.empty() || error != std::errc() || end != text.data() + text.size())
    throw InputError(fmt::format(
        "--seed {}: expected a whole number from 0 to 18446744073709551615 (2^64 - 1)", text));
  return seed;
}

// Blamed on the flag itself, not on the scene whose size it overrides.
void CheckSizeFlag(const char* flag, const std::optional<int>& value) {
  if (!value) return;
  if (*value <= 0)
    throw InputError(
        fmt::format("{} {}: the image size must be positive (at least 1 pixel)", flag, *value));
  if (*value > kMaxImageSide)
    throw InputError(fmt::format("{} {}: the image size is too large (at most {} per side)", flag,
                                 *value, kMaxImageSide));
}

int ThreadsToUse(int requested) {
  const int granted = GrantedThreads(requested);
  if (requested <= granted) return requested;
  fmt::print(stderr, "adaptrace: warning: --threads {} asked, {} granted ({} cores)\n", requested,
             granted, AvailableThreads());
  return granted;
}

void AddSamplingOptions(CLI::App* command, SamplingFlags& flags) {
  command
      ->add_option("--sampler", flags.sampler,
                   "Where every domain's samples come from: independent, stratified or sobol "
                   "(as render --sampler); overrides the scene's render.sampler, in the "
                   "reference and every run")
      ->check(CLI::IsMember({"independent", "stratified", "sobol"}));
  command
      ->add_option("--light-sampling", flags.light_sampling,
                   "Where shadow rays aim on a quad light: area or solid-angle (as render "
                   "--light-sampling); overrides the scene's render.light_sampling")
      ->check(CLI::IsMember({"area", "solid-angle"}));
  command
      ->add_option("--glossy-mis", flags.glossy_mis,
                   "on: glossy points sample the lights too (MIS); off: the lobe alone (as "
                   "render --glossy-mis); overrides the scene's render.glossy_mis")
      ->check(CLI::IsMember({"on", "off"}));
  AddTargetScopeOption(command, flags);
}

void AddTargetScopeOption(CLI::App* command, SamplingFlags& flags) {
  command
      ->add_option("--target-scope", flags.target_scope,
                   "What --target-error bounds for the auto methods: image (default; the "
                   "image's relMSE, the mean over its pixels: rays go where they lower it "
                   "most) or pixel (every pixel's own estimate; the image then ends below the "
                   "target); overrides the scene's render.target_scope")
      ->check(CLI::IsMember({"image", "pixel"}));
}

void ApplySamplingFlags(const SamplingFlags& flags, RenderSettings& settings) {
  // CLI11 checked the names.
  if (flags.sampler) settings.sampler = *ParseSampler(*flags.sampler);
  if (flags.light_sampling) settings.light_sampling = *ParseLightSampling(*flags.light_sampling);
  if (flags.glossy_mis) settings.glossy_mis = *flags.glossy_mis == "on";
  if (flags.target_scope) settings.target_scope = *ParseTargetScope(*flags.target_scope);
}

void AddTargetErrorsOption(CLI::App* command, std::vector<float>& target_errors) {
  command
      ->add_option("--target-error", target_errors,
                   "Comma-separated target errors (relMSE, e.g. 1e-3,1e-4) each auto run is "
                   "rendered with, as --eps sweeps the adaptive methods (default: the scene's "
                   "render.target_error)")
      ->delimiter(',')
      ->type_name("RELMSE,...");
}

void AddUniformCurveOptions(CLI::App* command, bool& no_curve, std::optional<int>& curve_max) {
  command->add_flag("--no-uniform-curve", no_curve,
                    "Do not render the uniform curve (no equal-error speedups)");
  command
      ->add_option("--curve-max", curve_max,
                   "Rays per point of the uniform curve's last point (default: --max); the curve "
                   "is rendered at 1, 2, 4, ... up to it")
      ->type_name("N");
}

int CheckCurveMax(bool no_curve, const std::optional<int>& curve_max) {
  if (!curve_max) return 0;
  if (no_curve) throw InputError("--curve-max and --no-uniform-curve: give one of them");
  if (*curve_max < 1 || *curve_max > kMaxRaysPerPoint)
    throw InputError(
        fmt::format("--curve-max: must be 1 to {}, got {}", kMaxRaysPerPoint, *curve_max));
  return *curve_max;
}

}  // namespace adaptrace::cli
