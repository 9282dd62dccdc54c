#pragma once
// One progress display for a long render: the tiles add to two atomic counters and a
// printer thread redraws one terminal line (percentage, elapsed, ETA, Mrays/s) a few
// times a second. Silent when stderr is not a terminal.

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

// "1 h 02 min", "3.4 s": durations for people.
std::string FormatDuration(double seconds);

}  // namespace adaptrace
