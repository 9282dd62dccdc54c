#pragma once
// Options that render, compare and figures share, read the same way by each.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>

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

}  // namespace adaptrace::cli
