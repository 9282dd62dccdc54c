#include <adaptrace/util/progress.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <exception>

namespace adaptrace {

ProgressReporter::ProgressReporter(std::string label, uint64_t total_work, bool enabled)
    : label_(std::move(label)),
      total_work_(total_work == 0 ? 1 : total_work),
      start_(std::chrono::steady_clock::now()),
      drawing_(enabled && isatty(fileno(stderr))) {
  if (!drawing_) return;
  printer_ = std::thread([this] {
    std::unique_lock lock(mutex_);
    while (!finished_) {
      Draw(false);
      wake_.wait_for(lock, std::chrono::milliseconds(250));
    }
  });
}

ProgressReporter::~ProgressReporter() { Finish(); }

void ProgressReporter::Finish() {
  {
    std::lock_guard lock(mutex_);
    if (finished_) return;
    finished_ = true;
  }
  wake_.notify_all();
  if (printer_.joinable()) printer_.join();
  if (drawing_) Draw(true);
}

void ProgressReporter::Draw(bool final_line) const {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const uint64_t done = std::min(work_done_.load(std::memory_order_relaxed), total_work_);
  const double fraction = static_cast<double>(done) / static_cast<double>(total_work_);
  const double mrays = elapsed > 0 ? rays_done_.load(std::memory_order_relaxed) / elapsed / 1e6 : 0;
  constexpr int kBarWidth = 30;
  const int filled = static_cast<int>(fraction * kBarWidth);
  std::string bar(filled, '=');
  if (filled < kBarWidth) bar += '>' + std::string(kBarWidth - filled - 1, ' ');
  std::string eta = "ETA --";
  if (fraction > 0.001 && !final_line) eta = "ETA " + FormatDuration(elapsed / fraction - elapsed);
  if (final_line) eta = "done";
  fmt::print(stderr, "\r{} [{}] {:5.1f}% {} {} {:.2f} Mrays/s\x1b[K{}", label_, bar, 100 * fraction,
             FormatDuration(elapsed), eta, mrays, final_line ? "\n" : "");
  std::fflush(stderr);
}

namespace {

// The current StatusLine, and the lock that keeps it alive while ShowStatus uses it.
std::mutex g_status_mutex;
StatusLine* g_status = nullptr;

}  // namespace

StatusLine::StatusLine(std::string label, bool enabled, std::chrono::milliseconds delay)
    : label_(std::move(label)),
      start_(std::chrono::steady_clock::now()),
      drawing_(enabled && isatty(fileno(stderr))),
      exceptions_(std::uncaught_exceptions()) {
  if (!drawing_) return;
  {
    std::lock_guard lock(g_status_mutex);
    previous_ = g_status;
    g_status = this;
  }
  printer_ = std::thread([this, delay] {
    std::unique_lock lock(mutex_);
    if (wake_.wait_for(lock, delay, [this] { return finished_; })) return;
    while (!finished_) {
      Draw(false);
      wake_.wait_for(lock, std::chrono::milliseconds(250));
    }
  });
}

StatusLine::~StatusLine() { Finish(); }

void StatusLine::Set(std::string status) {
  std::lock_guard lock(mutex_);
  status_ = std::move(status);
}

void StatusLine::Finish() {
  if (!drawing_) return;
  {
    std::lock_guard lock(g_status_mutex);
    if (g_status == this) g_status = previous_;
  }
  {
    std::lock_guard lock(mutex_);
    if (finished_) return;
    finished_ = true;
  }
  wake_.notify_all();
  printer_.join();
  std::lock_guard lock(mutex_);
  if (drawn_) Draw(true);
}

void StatusLine::Draw(bool final_line) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (final_line) {
    const bool failed = std::uncaught_exceptions() > exceptions_;
    fmt::print(stderr, "\r{}: {} {}\x1b[K\n", label_, failed ? "stopped after" : "done in",
               FormatDuration(elapsed));
  } else {
    fmt::print(stderr, "\r{}{}{} {}\x1b[K", label_, status_.empty() ? "" : ": ", status_,
               FormatDuration(elapsed));
  }
  std::fflush(stderr);
  drawn_ = true;
}

void ShowStatus(std::string status) {
  std::lock_guard lock(g_status_mutex);
  if (g_status != nullptr) g_status->Set(std::move(status));
}

std::string FormatDuration(double seconds) {
  if (seconds < 60) return fmt::format("{:.1f} s", seconds);
  const auto whole = static_cast<long>(seconds);
  if (whole < 3600) return fmt::format("{} min {:02} s", whole / 60, whole % 60);
  return fmt::format("{} h {:02} min", whole / 3600, (whole % 3600) / 60);
}

}  // namespace adaptrace
