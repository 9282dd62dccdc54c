#pragma once
// Input errors that carry where in a file they happened, formatted as compilers do:
//   scene.json:12:7: error: "radius" must be > 0, got -1

#include <stdexcept>
#include <string>

namespace adaptrace {

struct SourceLocation {
  std::string file;
  int line = 0;    // 1-based; 0 when the problem concerns the whole file
  int column = 0;  // 1-based; 0 when unknown
};

std::string FormatLocation(const SourceLocation& where);

// Anything wrong with what the user gave us (files, flags, sizes). The CLI prints what()
// and exits non-zero; nothing else in the program needs to catch it.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
  InputError(const SourceLocation& where, const std::string& message)
      : std::runtime_error(FormatLocation(where) + ": error: " + message), where_(where) {}
  const SourceLocation& where() const { return where_; }

 private:
  SourceLocation where_;
};

}  // namespace adaptrace
