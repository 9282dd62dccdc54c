#pragma once
// Where the time of a render goes, per distributed effect.
//
// An effect's estimator (the pixel loop for aa, motion and dof; the light sampling of one
// shading point for shadows; the lobe sampling of one glossy point) runs inside an
// EffectTimer. Timers nest: a glossy point's rays shade points that sample the light, and
// every pixel sample does both. So each effect gets two figures:
//   total: thread time inside its estimator, nested effects included;
//   self:  the same without the time of the effects nested in it.
// aa, motion and dof share one pixel loop (a camera sample carries a film position, a
// time and a lens point), so each of them that is on is charged that loop's time.
//
// Ticks are read from the CPU's time-stamp counter (x86, invariant on this hardware) and
// turned into seconds with a rate measured against steady_clock over the render, so a
// timer costs a few nanoseconds, not a system call per shading point.

#include <adaptrace/scene/render_settings.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>

#if defined(__x86_64__) || defined(__i386__)
#include <x86intrin.h>
#endif

namespace adaptrace {

inline uint64_t ReadTicks() {
#if defined(__x86_64__) || defined(__i386__)
  return __rdtsc();
#else
  return static_cast<uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
#endif
}

// Ticks per effect, summed over the timers of one or more threads.
struct EffectTicks {
  std::array<uint64_t, kEffectCount> total{};
  std::array<uint64_t, kEffectCount> self{};

  EffectTicks& operator+=(const EffectTicks& o) {
    for (int i = 0; i < kEffectCount; ++i) total[i] += o.total[i], self[i] += o.self[i];
    return *this;
  }
};

// The same in seconds of thread time (summed over threads, so up to threads x wall time).
struct EffectSeconds {
  std::array<double, kEffectCount> total{};
  std::array<double, kEffectCount> self{};

  // Spread over the render's threads: comparable with its wall time (the stats' time_s).
  double TotalPerThread(Effect e, int threads) const {
    return total[static_cast<int>(e)] / std::max(1, threads);
  }
  double SelfPerThread(Effect e, int threads) const {
    return self[static_cast<int>(e)] / std::max(1, threads);
  }
};

// Times the enclosing scope for the effects in `mask` (bit i = effect i), when the calling
// thread collects times (SetThreadEffectTicks); costs a thread-local load otherwise.
class EffectTimer {
 public:
  static constexpr uint32_t Bit(Effect e) { return 1u << static_cast<int>(e); }

  // Inline: a timer runs once per shading point, so the untimed path must be a load and a
  // branch, not a call.
  explicit EffectTimer(uint32_t mask) : mask_(sink_ ? mask : 0) {
    if (mask_) Start();
  }
  ~EffectTimer() {
    if (mask_) Stop();
  }
  EffectTimer(const EffectTimer&) = delete;
  EffectTimer& operator=(const EffectTimer&) = delete;

 private:
  friend void SetThreadEffectTicks(EffectTicks* sink);
  void Start();
  void Stop();

  static thread_local EffectTicks* sink_;
  static thread_local EffectTimer* innermost_;

  uint32_t mask_;
  uint64_t start_ = 0;
  uint64_t nested_ = 0;  // ticks of the timers that ran inside this one
  EffectTimer* parent_ = nullptr;
};

// Ticks of the calling thread's timers go to `sink` (null = timers off on this thread).
void SetThreadEffectTicks(EffectTicks* sink);

// Converts ticks to seconds with the rate of ticks to steady_clock over an interval.
class TickClock {
 public:
  TickClock();
  // Seconds per tick over the time since construction.
  double SecondsPerTick() const;
  EffectSeconds ToSeconds(const EffectTicks& ticks) const;

 private:
  std::chrono::steady_clock::time_point start_time_;
  uint64_t start_ticks_;
};

}  // namespace adaptrace
