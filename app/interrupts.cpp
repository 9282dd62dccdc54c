#include "interrupts.h"

#include <signal.h>
#include <unistd.h>

#include <cstring>

namespace adaptrace::cli {

namespace {

std::atomic<bool> g_interrupted{false};
std::atomic<bool> g_loading{false};
static_assert(std::atomic<bool>::is_always_lock_free, "read in a signal handler");

void Write(const char* text) {
  // Only async-signal-safe calls in here.
  [[maybe_unused]] const ssize_t ignored = write(STDERR_FILENO, text, std::strlen(text));
}

void OnSignal(int) {
  if (g_loading.load()) {
    Write("\nadaptrace: interrupted while loading the scene; nothing written\n");
    _exit(kInterruptedExitCode);
  }
  if (g_interrupted.exchange(true)) {
    Write("\nadaptrace: interrupted again, exiting now\n");
    _exit(kInterruptedExitCode);
  }
  Write("\nadaptrace: interrupted, stopping the render (again to exit at once)\n");
}

}  // namespace

const std::atomic<bool>& InstallInterruptHandlers() {
  static const bool installed = [] {
    struct sigaction action {};
    action.sa_handler = OnSignal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
    return true;
  }();
  (void)installed;
  return g_interrupted;
}

LoadingGuard::LoadingGuard() {
  InstallInterruptHandlers();
  g_loading.store(true);
}

LoadingGuard::~LoadingGuard() { g_loading.store(false); }

}  // namespace adaptrace::cli
