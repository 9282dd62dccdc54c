#pragma once
// How the report pages and tables write text and numbers: HTML escaping, exact and short
// forms of numbers, times.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace adaptrace {

// Text for HTML element content and attribute values: & < > " ' escaped.
std::string HtmlEscape(std::string_view text);

// A JSON number, or null when it is not finite (JSON has no infinity).
nlohmann::ordered_json JsonNumber(double value);

// Exact value for data-value attributes and CSV ("inf" for an infinite PSNR).
std::string ExactNumber(double value);

// Three significant digits in scientific notation ("1.234e-03"), "0" for zero.
std::string SciNumber(double value);

// Digits grouped by thousands with thin spaces: "1 234 567".
std::string GroupedNumber(uint64_t value);

// "20.89 s", "0.044 s": a caption's time.
std::string FormatSeconds(double seconds);

}  // namespace adaptrace
