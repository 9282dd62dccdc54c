#pragma once
// The progress display of a comparison: one line per render on stderr, with an ETA.

#include <adaptrace/scene/render_settings.h>

#include <chrono>
#include <string>
#include <vector>

namespace adaptrace {

// Relative cost of a render with these settings, for the ETA: the product over effects of
// 1 (off), N (uniform) or 1 + N/20 (adaptive).
double EstimatedCost(const RenderSettings& settings);

// "[3/7] fig5: tpm eps 0.05 ... ETA 1 min 20 s" lines on stderr, one per render; the ETA is
// the finished renders' seconds per unit of EstimatedCost times the cost still to come.
class CompareProgress {
 public:
  explicit CompareProgress(bool enabled) : enabled_(enabled) {}
  void Plan(double cost) { planned_.push_back(cost); }  // every render, in order, first
  void Begin(const std::string& what);                  // the next planned render starts
  void End();                                           // it finished
  int planned() const { return static_cast<int>(planned_.size()); }
  double elapsed() const;

 private:
  bool enabled_;
  std::vector<double> planned_;
  int next_ = 0;
  bool running_ = false;
  double done_cost_ = 0, done_seconds_ = 0;
  std::chrono::steady_clock::time_point started_, first_ = std::chrono::steady_clock::now();
};

}  // namespace adaptrace
