#pragma once
// --seed, shared by render, compare and figures. adaptrace parses it itself: CLI11 reads
// "-1" into a uint64_t as 2^64 - 1 and would wrap other out-of-range values silently.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

namespace adaptrace::cli {

// Adds --seed to `command`, kept as text in `seed` (default "0") until ParseSeed reads it.
CLI::Option* AddSeedOption(CLI::App* command, std::string& seed, const std::string& description);

// A whole number from 0 to 2^64 - 1; anything else (a sign, 2^64, "12abc", "") throws
// InputError naming --seed and the text.
uint64_t ParseSeed(const std::string& text);

}  // namespace adaptrace::cli
