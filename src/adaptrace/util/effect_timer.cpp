#include <adaptrace/util/effect_timer.h>

namespace adaptrace {

thread_local EffectTicks* EffectTimer::sink_ = nullptr;
thread_local EffectTimer* EffectTimer::innermost_ = nullptr;

void SetThreadEffectTicks(EffectTicks* sink) {
  EffectTimer::sink_ = sink;
  EffectTimer::innermost_ = nullptr;
}

void EffectTimer::Start() {
  parent_ = innermost_;
  innermost_ = this;
  start_ = ReadTicks();
}

void EffectTimer::Stop() {
  const uint64_t elapsed = ReadTicks() - start_;
  const uint64_t self = elapsed > nested_ ? elapsed - nested_ : 0;
  for (int i = 0; i < kEffectCount; ++i) {
    if (!(mask_ & (1u << i))) continue;
    sink_->total[i] += elapsed;
    sink_->self[i] += self;
  }
  if (parent_) parent_->nested_ += elapsed;
  innermost_ = parent_;
}

TickClock::TickClock() : start_time_(std::chrono::steady_clock::now()), start_ticks_(ReadTicks()) {}

double TickClock::SecondsPerTick() const {
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time_).count();
  const uint64_t ticks = ReadTicks() - start_ticks_;
  return ticks > 0 ? seconds / static_cast<double>(ticks) : 0.0;
}

EffectSeconds TickClock::ToSeconds(const EffectTicks& ticks) const {
  const double rate = SecondsPerTick();
  EffectSeconds seconds;
  for (int i = 0; i < kEffectCount; ++i) {
    seconds.total[i] = static_cast<double>(ticks.total[i]) * rate;
    seconds.self[i] = static_cast<double>(ticks.self[i]) * rate;
  }
  return seconds;
}

}  // namespace adaptrace
