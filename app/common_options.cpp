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

}  // namespace adaptrace::cli
