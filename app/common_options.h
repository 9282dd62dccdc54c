#pragma once
// Options that render, compare and figures share, read the same way by each.

#include <adaptrace/scene/render_settings.h>

#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace adaptrace::cli {

// --seed: adaptrace parses it itself, since CLI11 reads "-1" into a uint64_t as 2^64 - 1.
// Adds --seed to `command`, kept as text in `seed` (default "0") until ParseSeed reads it.
CLI::Option* AddSeedOption(CLI::App* command, std::string& seed, const std::string& description);

// A whole number from 0 to 2^64 - 1; anything else (a sign, 2^64, "12abc", "") throws
// InputError naming --seed and the text.
uint64_t ParseSeed(const std::string& text);

// --width / --height (`flag`) given as `value`: throws InputError naming the flag when it is
// not a possible image side. Nothing when not given.
void CheckSizeFlag(const char* flag, const std::optional<int>& value);

// --threads N: N itself (0 = all cores), or, when N is more than oneTBB grants this process,
// what it grants, with a warning that says so (TBB would print its own and run N).
int ThreadsToUse(int requested);

// --sampler, --light-sampling, --glossy-mis, --target-scope, spelled and checked as `render` spells
// them; each, when given, overrides the scene's render section.
struct SamplingFlags {
  std::optional<std::string> sampler;         // independent | stratified | sobol
  std::optional<std::string> light_sampling;  // area | solid-angle
  std::optional<std::string> glossy_mis;      // on | off
  std::optional<std::string> target_scope;    // image | pixel: what --target-error bounds
};
void AddSamplingOptions(CLI::App* command, SamplingFlags& flags);
// --target-scope alone (render spells its other sampling flags itself).
void AddTargetScopeOption(CLI::App* command, SamplingFlags& flags);
void ApplySamplingFlags(const SamplingFlags& flags, RenderSettings& settings);

// --target-error E1,E2,...: the target errors the auto runs of compare and figures sweep.
void AddTargetErrorsOption(CLI::App* command, std::vector<float>& target_errors);

// --no-uniform-curve and --curve-max N: whether compare/figures render the uniform curve of
// the equal-error speedups, and up to how many rays per point.
void AddUniformCurveOptions(CLI::App* command, bool& no_curve, std::optional<int>& curve_max);
// The checked --curve-max (0 when not given: the runs' maximum): InputError when outside 1 to
// kMaxRaysPerPoint, or given with
// --no-uniform-curve.
int CheckCurveMax(bool no_curve, const std::optional<int>& curve_max);

}  // namespace adaptrace::cli
