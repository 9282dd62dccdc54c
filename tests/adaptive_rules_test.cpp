// The refinement rules the adaptive methods share (adaptive/refinement.h, adaptive/sqm.h) on
// synthetic sample sequences and domains, no scene: RefineByDoubling's exact counts and
// stopping rule, and StratifiedQuadrants' counts, stratification, reuse and splitting.
// (Each named method on fake domains: adaptive_fake_domain_test.cpp.)

#include <adaptrace/adaptive/refinement.h>
#include <adaptrace/adaptive/sqm.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace adaptrace {
namespace {

// ----------------------------------------------------------------------------------------
// 1. Doubling refinement on a synthetic sample sequence.

// Samples of `value(k)`, drawn on request; mean() is the mean of those drawn.
class SyntheticSequence {
 public:
  SyntheticSequence(std::function<Rgb(int)> value, int initial) : value_(std::move(value)) {
    Draw(0, initial);
  }
  int Refine(int max, float eps) {
    return RefineByDoubling(
        count_, max, eps,
        [&](int begin, int end) {
          EXPECT_EQ(begin, count_) << "draws continue the sequence";
          EXPECT_LE(end, max) << "never beyond the maximum";
          draws_.push_back({begin, end});
          Draw(begin, end);
        },
        [&] { return sum_ / static_cast<float>(count_); });
  }
  int count() const { return count_; }
  const std::vector<std::pair<int, int>>& draws() const { return draws_; }

 private:
  void Draw(int begin, int end) {
    for (int k = begin; k < end; ++k) sum_ += value_(k);
    count_ = end;
  }
  std::function<Rgb(int)> value_;
  Rgb sum_{0.0f};
  int count_ = 0;
  std::vector<std::pair<int, int>> draws_;
};

// Samples 0..3 have green 1, the rest 0 (red and blue constant): the mean after n samples
// is 4 / n, so the doubling to n moves it by exactly 4 / n (0.5, 0.25, 0.125, ...).
Rgb FourThenZeros(int k) { return {0.5f, k < 4 ? 1.0f : 0.0f, 0.25f}; }

struct DoublingCase {
  int max;
  float eps;
  int expected;
};

class Doubling : public ::testing::TestWithParam<DoublingCase> {};

TEST_P(Doubling, StopsAtTheFirstDoublingWhoseMeanMovesLessThanEpsOrAtTheMaximum) {
  const auto [max, eps, expected] = GetParam();
  SyntheticSequence sequence(FourThenZeros, 4);
  const int count = sequence.Refine(max, eps);
  EXPECT_EQ(count, expected) << "max " << max << " eps " << eps;
  EXPECT_EQ(sequence.count(), count);
  EXPECT_LE(count, max);
  // The draws are the doublings 4 -> 8 -> 16 ..., the last one cut at the maximum.
  std::vector<std::pair<int, int>> doublings;
  for (int n = 4; n < count; n = std::min(2 * n, max))
    doublings.push_back({n, std::min(2 * n, max)});
  EXPECT_EQ(sequence.draws(), doublings);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, Doubling,
    ::testing::Values(DoublingCase{256, 1.0f, 8},     // 0.5 < 1
                      DoublingCase{256, 0.5f, 16},    // strict: 0.5 is not < 0.5
                      DoublingCase{256, 0.3f, 16},    // 0.25
                      DoublingCase{256, 0.2f, 32},    // 0.125
                      DoublingCase{256, 0.125f, 64},  // 0.125 is not < 0.125; 0.0625 is
                      DoublingCase{256, 0.1f, 64},    //
                      DoublingCase{256, 0.02f, 256},  // 4/256 < 0.02 at the maximum
                      DoublingCase{256, 0.01f, 256},  // never settles: the maximum
                      DoublingCase{256, 0.0f, 256},   // eps 0: always the maximum
                      DoublingCase{100, 0.01f, 100},  // 64 -> 100, not 128
                      DoublingCase{100, 0.0f, 100},   //
                      DoublingCase{40, 0.2f, 32},     // settles before the maximum
                      DoublingCase{20, 0.2f, 20},     // 16 -> 20 is the last step
                      DoublingCase{8, 0.0f, 8},       // one doubling
                      DoublingCase{5, 0.0f, 5},       // 4 -> 5
                      DoublingCase{4, 0.0f, 4}),      // already at the maximum: no draw
    [](const auto& info) {
      return fmt::format("Max{}Eps{}", info.param.max,
                         static_cast<int>(std::lround(info.param.eps * 1000)));
    });

TEST(Doubling, ConstantSequenceStopsAfterOneDoublingAndEpsZeroNever) {
  const auto constant = [](int) { return Rgb(0.3f, 0.2f, 0.1f); };
  SyntheticSequence settles(constant, 4);
  EXPECT_EQ(settles.Refine(256, 0.05f), 8);
  SyntheticSequence never(constant, 4);
  EXPECT_EQ(never.Refine(256, 0.0f), 256) << "a change of 0 is not < 0";
}

// ----------------------------------------------------------------------------------------
// 2. The stratified quadrant method on synthetic domains.

static_assert(SqmMaxSamples(0, false) == 4 && SqmMaxSamples(0, true) == 4);
static_assert(SqmMaxSamples(1, false) == 20 && SqmMaxSamples(1, true) == 16);

TEST(Sqm, MaxSamplesFollowTheDocumentedFormula) {
  EXPECT_EQ(SqmMaxSamples(3, false), 340);  // 4 + 16 + 64 + 256, the paper's count
  EXPECT_EQ(SqmMaxSamples(3, true), 256);   // 4 + 12 + 48 + 192 = 4^4
  for (int depth = 0; depth <= 8; ++depth) {
    int discard = 0, leaves = 1;
    for (int level = 0; level <= depth; ++level) discard += leaves *= 4;
    EXPECT_EQ(SqmMaxSamples(depth, false), discard) << depth;
    EXPECT_EQ(SqmMaxSamples(depth, true), leaves) << depth;  // one sample per leaf square
  }
}

// A domain that records every sample; its colour is a function of the draw order and the
// point.
struct RecordingDomain {
  using Value = Rgb;
  std::function<Rgb(int index, Vec2 point)> colour;
  std::vector<uint64_t> nodes;
  std::vector<Vec2> points;
  std::vector<Rgb> values;

  Rgb Sample(uint64_t node, Vec2 point) {
    const Rgb value = colour(static_cast<int>(values.size()), point);
    nodes.push_back(node), points.push_back(point), values.push_back(value);
    return value;
  }
  Rgb Colour(const Rgb& v) const { return v; }
  static Rgb Average(const std::array<Rgb, 4>& v) { return (v[0] + v[1] + v[2] + v[3]) * 0.25f; }
};

// The square and level of a node id (top quadrants 1..4 at level 0; children of k are
// 4k+1..4k+4).
struct NodeInfo {
  DomainSquare square;
  int level = -1;
};
NodeInfo Node(uint64_t id) {
  std::vector<int> quadrants;
  for (; id > 0; id = (id - 1) / 4) quadrants.push_back(static_cast<int>((id - 1) % 4));
  NodeInfo info;
  for (auto q = quadrants.rbegin(); q != quadrants.rend(); ++q)
    info.square = info.square.Quadrant(*q);
  info.level = static_cast<int>(quadrants.size()) - 1;
  return info;
}

bool Inside(const DomainSquare& s, Vec2 p) {
  return p.x >= s.origin.x && p.x < s.origin.x + s.size && p.y >= s.origin.y &&
         p.y < s.origin.y + s.size;
}

struct SqmRun {
  RecordingDomain domain;
  SqmResult result;
  Rgb estimate;
};

SqmRun RunSqm(std::function<Rgb(int, Vec2)> colour, int depth, bool reuse, float eps,
              uint64_t seed = 1) {
  SqmRun run;
  run.domain.colour = std::move(colour);
  const SqmSettings settings{depth, reuse, eps};
  run.estimate = StratifiedQuadrants<RecordingDomain>(run.domain, settings, RandomStream(seed))
                     .Estimate(&run.result);
  return run;
}

// Black and white by draw order: any 3 or 4 consecutive samples (one level of one node)
// disagree, so every quadrant differs from the mean and eps 0 refines everything.
Rgb Alternating(int index, Vec2) { return Rgb(index % 2 ? 1.0f : 0.0f); }

class SqmModes : public ::testing::TestWithParam<bool> {};

TEST_P(SqmModes, AlwaysRefiningDomainDrawsExactlyTheMaximumAndStratifies) {
  const bool reuse = GetParam();
  for (int depth = 0; depth <= 4; ++depth) {
    const SqmRun run = RunSqm(Alternating, depth, reuse, 0.0f, 10 + depth);
    const RecordingDomain& d = run.domain;
    const std::string what = fmt::format("depth {} reuse {}", depth, reuse);
    EXPECT_EQ(run.result.samples, SqmMaxSamples(depth, reuse)) << what;
    EXPECT_EQ(static_cast<int>(d.values.size()), run.result.samples) << what;
    EXPECT_EQ(run.result.refined, depth > 0) << what;

    // Every sample lies in its node's square; no node is sampled twice.
    EXPECT_EQ(std::set<uint64_t>(d.nodes.begin(), d.nodes.end()).size(), d.nodes.size()) << what;
    std::vector<int> per_level(depth + 1, 0);
    for (size_t i = 0; i < d.nodes.size(); ++i) {
      const NodeInfo node = Node(d.nodes[i]);
      ASSERT_TRUE(node.level >= 0 && node.level <= depth) << what;
      EXPECT_TRUE(Inside(node.square, d.points[i])) << what << " node " << d.nodes[i];
      ++per_level[node.level];
    }
    // The leaves: one sample in each of the 4^(depth+1) finest squares, counting the reused
    // ones; without reuse that holds for every level separately.
    const int side = 1 << (depth + 1);
    std::vector<int> leaf(side * side, 0);
    Rgb leaf_sum(0.0f);
    for (size_t i = 0; i < d.points.size(); ++i) {
      if (!reuse && Node(d.nodes[i]).level != depth) continue;
      const int cx = static_cast<int>(d.points[i].x * side),
                cy = static_cast<int>(d.points[i].y * side);
      ++leaf[cy * side + cx];
      leaf_sum += d.values[i];
    }
    for (int k = 0; k < side * side; ++k) EXPECT_EQ(leaf[k], 1) << what << " leaf " << k;
    for (int level = 0; level <= depth; ++level) {
      const int squares = 1 << (2 * (level + 1));
      EXPECT_EQ(per_level[level], reuse && level > 0 ? squares * 3 / 4 : squares) << what;
    }
    // Fully refined, the estimate is the equal-weight mean of the leaf samples.
    EXPECT_FLOAT_EQ(run.estimate.x, leaf_sum.x / static_cast<float>(side * side)) << what;
  }
}

// Reuse: a node's new samples never fall in the subquadrant that holds its parent's.
TEST(Sqm, ReuseNeverDrawsInTheQuadrantHoldingTheInheritedSample) {
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    const SqmRun run = RunSqm(Alternating, 3, true, 0.0f, seed);
    const RecordingDomain& d = run.domain;
    // The sample a node inherits: the one its parent's square holds, drawn by the parent
    // itself or inherited by the parent from further up.
    const auto inherited = [&](uint64_t node, Vec2* point) {
      const DomainSquare parent_square = Node((node - 1) / 4).square;
      for (uint64_t owner = (node - 1) / 4; owner > 0; owner = (owner - 1) / 4)
        for (size_t i = 0; i < d.nodes.size(); ++i)
          if (d.nodes[i] == owner && Inside(parent_square, d.points[i])) {
            *point = d.points[i];
            return true;
          }
      return false;
    };
    for (uint64_t node : d.nodes) {
      if (node <= 4) continue;  // the top level inherits nothing
      Vec2 point;
      ASSERT_TRUE(inherited(node, &point)) << "node " << node;
      EXPECT_FALSE(Inside(Node(node).square, point))
          << "node " << node << " sampled in the quadrant of its inherited sample";
    }
  }
}

TEST_P(SqmModes, ConstantDomainDrawsExactlyFour) {
  for (int depth = 0; depth <= 4; ++depth)
    for (float eps : {0.0f, 0.05f}) {
      const SqmRun run =
          RunSqm([](int, Vec2) { return Rgb(0.25f, 0.5f, 0.75f); }, depth, GetParam(), eps);
      EXPECT_EQ(run.result.samples, 4) << "depth " << depth;
      EXPECT_FALSE(run.result.refined);
      EXPECT_EQ(run.estimate, Rgb(0.25f, 0.5f, 0.75f));
    }
}

// Only the quadrant [1/2, 1)^2 is bright: its colour (1) differs from the mean (1/4) by
// 3/4, the others by 1/4. eps 1/2 splits just that quadrant, whose children are flat:
// 4 + 4 samples (4 + 3 reusing); eps 3/4 splits nothing (the difference must exceed eps).
TEST_P(SqmModes, SplitsOnlyTheQuadrantsThatDifferByMoreThanEps) {
  const auto bright_corner = [](int, Vec2 p) {
    return Rgb(p.x >= 0.5f && p.y >= 0.5f ? 1.0f : 0.0f);
  };
  const SqmRun split = RunSqm(bright_corner, 3, GetParam(), 0.5f);
  EXPECT_EQ(split.result.samples, GetParam() ? 7 : 8);
  EXPECT_TRUE(split.result.refined);
  EXPECT_EQ(split.estimate.x, 0.25f);
  const SqmRun not_split = RunSqm(bright_corner, 3, GetParam(), 0.75f);
  EXPECT_EQ(not_split.result.samples, 4);
  EXPECT_FALSE(not_split.result.refined);
}

INSTANTIATE_TEST_SUITE_P(Modes, SqmModes, ::testing::Bool(), [](const auto& info) {
  return std::string(info.param ? "Reuse" : "Discard");
});

}  // namespace
}  // namespace adaptrace
