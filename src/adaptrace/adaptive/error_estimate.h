#pragma once
// What the `auto` methods stop on: the error of a point's mean estimated from its own
// samples, checked when the count reaches a power of two (a prefix that the samplers keep
// stratified), in the units of the metric the renders are judged by.
//
// The estimate: the samples drawn so far, in order, fall into kBlocks consecutive blocks of
// equal size. Each block of a power-of-two prefix aligned to its size is itself a stratified
// (net) subset of the sequence, so the block means are honest independent-looking estimates;
// their spread over kBlocks - 1 degrees of freedom gives the variance of the overall mean.
// For independent samples that is unbiased; for stratified or low-discrepancy ones the full
// prefix is better than its blocks suggest, so the estimate errs on the side of sampling on.

#include <adaptrace/util/vecmath.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace adaptrace {

// Checks at min, 2 min, 4 min, ... capped at max; min is rounded up to a power of two.
class StoppingSchedule {
 public:
  StoppingSchedule(int min_samples, int max_samples) : max_(std::max(1, max_samples)) {
    first_ = 1;
    while (first_ < min_samples && first_ < max_) first_ *= 2;
    first_ = std::min(first_, max_);
  }
  int first() const { return first_; }
  int max() const { return max_; }
  // The next count to check after `count`; `count` itself once it is the maximum.
  int Next(int count) const { return std::min(2 * count, max_); }

 private:
  int first_;
  int max_;
};

// Sums of the samples of a point in kBlocks consecutive blocks, as the count doubles.
class BlockedMean {
 public:
  static constexpr int kBlocks = 16;

  // Sample `index` (0, 1, 2, ... in order) with value `value`, drawn towards a total of
  // `target` samples (a power of two times the schedule's first count). Call Grow(target)
  // before adding the samples beyond the current count.
  void Grow(int target) {
    if (count_ >= kBlocks) {  // the current blocks become the first half of the new ones
      for (int j = 0; j < kBlocks / 2; ++j) blocks_[j] = blocks_[2 * j] + blocks_[2 * j + 1];
      for (int j = kBlocks / 2; j < kBlocks; ++j) blocks_[j] = Rgb(0.0f);
    }
    target_ = target;
  }
  void Add(const Rgb& value) {
    // A last step capped at a maximum that is no power of two times the first count (100
    // after 64) would run past the blocks: its rest goes into the last one (whose mean, and
    // so the estimate at that maximum, then errs high).
    const int block =
        target_ <= kBlocks ? count_ : std::min(count_ / (target_ / kBlocks), kBlocks - 1);
    blocks_[block] += value;
    total_ += value;
    ++count_;
  }

  int count() const { return count_; }
  Rgb Mean() const { return total_ / static_cast<float>(count_); }
  // The estimated variance of Mean(), per channel: the blocks' spread. Needs a count that is
  // a multiple of kBlocks or at most kBlocks, and at least two samples.
  Rgb VarianceOfMean() const {
    const int blocks = std::min(count_, kBlocks);
    const float size = static_cast<float>(count_ / blocks);
    const Rgb mean = Mean();
    Rgb spread(0.0f);
    for (int j = 0; j < blocks; ++j) {
      const Rgb d = blocks_[j] / size - mean;
      spread += d * d;
    }
    return spread / static_cast<float>(blocks * (blocks - 1));
  }
  // The same from 4 blocks of 4 (count at least kBlocks): with VarianceOfMean, how fast the
  // spread falls with the block size, which is how fast this sequence converges
  // (ConvergenceRatio).
  Rgb VarianceOfMeanFromQuarters() const {
    const float size = static_cast<float>(count_) / 4;
    const Rgb mean = Mean();
    Rgb spread(0.0f);
    for (int q = 0; q < 4; ++q) {
      const Rgb d =
          (blocks_[4 * q] + blocks_[4 * q + 1] + blocks_[4 * q + 2] + blocks_[4 * q + 3]) / size -
          mean;
      spread += d * d;
    }
    return spread / 12.0f;
  }

 private:
  std::array<Rgb, kBlocks> blocks_{};
  Rgb total_{0.0f};
  int count_ = 0;
  int target_ = 0;
};

// How much better a whole prefix is than its kBlocks blocks' spread says, measured over many
// points rather than assumed. For independent samples both spreads estimate the variance of
// the mean; for a sequence whose variance falls as n^-a, the spread of 4 blocks is
// 4^(1-a) times that of 16, and the whole mean's variance is 16^(1-a) = (that ratio)^2
// times the 16 blocks' estimate. Summed over points (the noisiest weigh most, as they do in
// an image's relMSE), the ratio is stable where one point's 4 blocks are not.
class ConvergenceRatio {
 public:
  template <class RelativeError>
  void Add(const BlockedMean& mean, RelativeError&& relative) {
    if (mean.count() < BlockedMean::kBlocks) return;
    fine_ += relative(mean.VarianceOfMean(), mean.Mean());
    coarse_ += relative(mean.VarianceOfMeanFromQuarters(), mean.Mean());
  }
  // The factor on the 16 blocks' estimate: between 1/16 (a = 2) and 1 (independent);
  // `prior` without data.
  float Faster(float prior) const {
    if (!(fine_ > 0)) return prior;
    const double ratio = Ratio();
    return static_cast<float>(ratio * ratio);
  }
  // The exponent a itself (the variance of the mean falls as n^-a), `prior` without data.
  float Exponent(float prior) const {
    return fine_ > 0 ? static_cast<float>(1 - std::log(Ratio()) / std::log(4.0)) : prior;
  }

 private:
  double Ratio() const { return std::clamp(coarse_ / fine_, 0.25, 1.0); }

  double fine_ = 0, coarse_ = 0;
};

// The relMSE that a squared error per channel amounts to at value `mean`, as
// report/metrics.h measures it: the mean over channels of e / (mean^2 + 0.01).
inline float RelativeSquaredError(const Rgb& squared_error, const Rgb& mean) {
  return (squared_error.x / (mean.x * mean.x + 0.01f) +
          squared_error.y / (mean.y * mean.y + 0.01f) +
          squared_error.z / (mean.z * mean.z + 0.01f)) /
         3.0f;
}

}  // namespace adaptrace
