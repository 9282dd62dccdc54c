#pragma once
// Progress on the terminal. One display for a long render: the tiles add to two atomic counters and
// a printer thread redraws one terminal line (percentage, elapsed, ETA, Mrays/s) a few times a
// second; and a status line for loading. Silent when stderr is not a terminal.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

namespace adaptrace {

class ProgressReporter {
 public:
  // `enabled` false (or stderr not a terminal) draws nothing.
  ProgressReporter(std::string label, uint64_t total_work, bool enabled);
  ~ProgressReporter();  // finishes the line

  void Add(uint64_t work, uint64_t rays) {
    work_done_.fetch_add(work, std::memory_order_relaxed);
    rays_done_.fetch_add(rays, std::memory_order_relaxed);
  }
  void Finish();

 private:
  void Draw(bool final_line) const;

  std::string label_;
  uint64_t total_work_;
  std::atomic<uint64_t> work_done_{0};
  std::atomic<uint64_t> rays_done_{0};
  std::chrono::steady_clock::time_point start_;
  bool drawing_ = false;
  bool finished_ = false;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::thread printer_;
};

// One terminal line for work of no known length (loading a scene): "adaptrace: loading
// scene.json: mesh big.obj (74 MB) 45% 2.1 s", redrawn a few times a second. Drawn only once
// the work has taken `delay`, so that quick loads stay silent, and only when stderr is a
// terminal; if it was drawn, it ends as "adaptrace: loading scene.json: done in 3.4 s" (or
// "stopped after 3.4 s" when it ends by an exception, such as an error in the file).
// While it lives it is the current status line: ShowStatus() anywhere updates it.
class StatusLine {
 public:
  StatusLine(std::string label, bool enabled,
             std::chrono::milliseconds delay = std::chrono::milliseconds(1000));
  ~StatusLine();  // finishes the line
  StatusLine(const StatusLine&) = delete;
  StatusLine& operator=(const StatusLine&) = delete;

  void Set(std::string status);
  void Finish();

 private:
  void Draw(bool final_line);  // with mutex_ held

  std::string label_;
  std::string status_;
  std::chrono::steady_clock::time_point start_;
  bool drawing_ = false;
  bool drawn_ = false;
  bool finished_ = false;
  StatusLine* previous_ = nullptr;  // the current line before this one
  int exceptions_ = 0;              // std::uncaught_exceptions() when it began
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::thread printer_;
};

// What the current StatusLine says it is doing ("parsing", "mesh big.obj 45%"); nothing
// without one. Safe from any thread.
void ShowStatus(std::string status);

// "1 h 02 min", "3.4 s": durations for people.
std::string FormatDuration(double seconds);

}  // namespace adaptrace
