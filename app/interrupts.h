#pragma once
// Ctrl-C and SIGTERM. During a long render the first asks the render to stop (it writes
// what it has), a second exits at once. While a scene loads (LoadingGuard) the first exits at
// once: nothing is written yet, and assimp's import of a big mesh cannot be stopped midway.

#include <atomic>
#include <stdexcept>

namespace adaptrace::cli {

// Installs the handlers (once) and returns the flag the first signal sets.
const std::atomic<bool>& InstallInterruptHandlers();

// While one lives (with the handlers installed), a signal exits at once with status 130 and
// "adaptrace: interrupted while loading the scene; nothing written". Only for work that
// writes no file: an exit in the middle of a write would leave its temporary file behind.
class LoadingGuard {
 public:
  LoadingGuard();
  ~LoadingGuard();
  LoadingGuard(const LoadingGuard&) = delete;
  LoadingGuard& operator=(const LoadingGuard&) = delete;
};

// Thrown after a render was interrupted and its partial outputs were written; main()
// turns it into exit status 130.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr int kInterruptedExitCode = 130;

}  // namespace adaptrace::cli
