#include <adaptrace/effect_timer.h>

namespace adaptrace {

namespace {
thread_local EffectTicks* t_sink = nullptr;
thread_local EffectTimer* t_innermost = nullptr;
}  // namespace

void SetThreadEffectTicks(EffectTicks* sink) {
  t_sink = sink;
  t_innermost = nullptr;
}

EffectTimer::EffectTimer(uint32_t mask) : mask_(t_sink ? mask : 0) {
  if (!mask_) return;
  parent_ = t_innermost;
  t_innermost = this;
  start_ = ReadTicks();
}

EffectTimer::~EffectTimer() {
  if (!mask_) return;
  const uint64_t elapsed = ReadTicks() - start_;
  const uint64_t self = elapsed > nested_ ? elapsed - nested_ : 0;
  for (int i = 0; i < kEffectCount; ++i) {
    if (!(mask_ & (1u << i))) continue;
    t_sink->total[i] += elapsed;
    t_sink->self[i] += self;
  }
  if (parent_) parent_->nested_ += elapsed;
  t_innermost = parent_;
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
