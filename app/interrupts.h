#pragma once
// Ctrl-C and SIGTERM during a long render: the first asks the render to stop (it writes
// what it has), a second exits at once.

#include <atomic>
#include <stdexcept>

namespace adaptrace::cli {

// Installs the handlers (once) and returns the flag the first signal sets.
const std::atomic<bool>& InstallInterruptHandlers();

// Thrown after a render was interrupted and its partial outputs were written; main()
// turns it into exit status 130.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr int kInterruptedExitCode = 130;

}  // namespace adaptrace::cli
