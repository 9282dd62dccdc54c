#include <adaptrace/report/compare_progress.h>
#include <adaptrace/util/progress.h>
#include <fmt/format.h>

#include <algorithm>
#include <cstdio>

namespace adaptrace {

double EstimatedCost(const RenderSettings& settings) {
  double cost = 1;
  for (Effect e : kAllEffects) {
    const EffectSettings& s = settings[e];
    if (s.method == Method::kBaseline) continue;
    // auto spends more than the paper's probes where the error is high: a guess between.
    cost *= IsAdaptive(s.method)        ? 1 + s.rays / 20.0
            : s.method == Method::kAuto ? 1 + s.rays / 8.0
                                        : s.rays;
  }
  return cost;
}

double CompareProgress::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - first_).count();
}

void CompareProgress::Begin(const std::string& what) {
  if (running_) End();
  running_ = true;
  started_ = std::chrono::steady_clock::now();
  if (!enabled_) return;
  const int total = std::max(planned(), next_ + 1);
  double remaining = 0;
  for (size_t i = next_; i < planned_.size(); ++i) remaining += planned_[i];
  std::string eta = "ETA --";
  if (done_cost_ > 0) eta = "ETA " + FormatDuration(done_seconds_ / done_cost_ * remaining);
  fmt::print(stderr, "[{}/{}] {} ... {}\n", next_ + 1, total, what, eta);
  std::fflush(stderr);
}

void CompareProgress::End() {
  if (!running_) return;
  running_ = false;
  done_seconds_ +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  if (next_ < planned()) done_cost_ += planned_[next_];
  ++next_;
}

}  // namespace adaptrace
