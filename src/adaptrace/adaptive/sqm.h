#pragma once
// SQM, the paper's stratified quadrant method (section 3, and over the light in section 4):
//   test   one sample in each quadrant of the domain; a quadrant whose colour differs from
//          the four's mean by more than eps is split
//   rule   quadrant recursion: a split quadrant gets the same test on its own four
//          quadrants, down to `depth` levels below the first four samples; with `reuse` a
//          split quadrant keeps its sample for the subquadrant that holds it
// The estimate is the equal-area mean of the quadrants' estimates.

#include <adaptrace/adaptive/domain.h>
#include <adaptrace/adaptive/refinement.h>
#include <adaptrace/util/random.h>
#include <adaptrace/util/vecmath.h>

#include <array>
#include <cstdint>

namespace adaptrace {

// A square of the unit domain.
struct DomainSquare {
  Vec2 origin{0, 0};
  float size = 1;
  DomainSquare Quadrant(int q) const {
    const float half = 0.5f * size;
    return {
        {origin.x + half * static_cast<float>(q & 1), origin.y + half * static_cast<float>(q >> 1)},
        half};
  }
  int QuadrantOf(Vec2 p) const {
    const float half = 0.5f * size;
    return (p.x >= origin.x + half ? 1 : 0) + (p.y >= origin.y + half ? 2 : 0);
  }
  Vec2 Point(Vec2 u) const { return {origin.x + size * u.x, origin.y + size * u.y}; }
};

struct SqmSettings {
  int depth = 3;       // recursion levels below the first four samples
  bool reuse = false;  // reuse the parent sample in the subquadrant that holds it
  float eps = 0.05f;
};

struct SqmResult {
  int samples = 0;  // samples drawn (= rays for one ray per sample)
  bool refined = false;
};

// Samples drawn by a full SQM recursion to `depth`: 4 + 16 + ... + 4^(depth+1) when the
// parent's samples are discarded (the paper: 340 at depth 3), 4 + 12 + ... when reused
// (256 at depth 3).
constexpr int SqmMaxSamples(int depth, bool reuse) {
  int total = 4, level = 4;
  for (int d = 1; d <= depth; ++d) {
    level *= 4;
    total += reuse ? level - level / 4 : level;
  }
  return total;
}

// The recursion over the unit square, for a QuadrantDomain (domain.h): Value is a sample's
// result (a colour, light sums, ...), Sample(node, point) one sample at `point` in [0,1)^2,
// Colour(value) what the test compares, Average the four quadrants' equal-area mean.
// `random` places node k's sample uniformly in its square (node ids: the four top
// quadrants are 1..4, the children of node k are 4k+1..4k+4).
template <QuadrantDomain Domain>
class StratifiedQuadrants {
 public:
  using Value = typename Domain::Value;

  StratifiedQuadrants(Domain& domain, const SqmSettings& settings, const RandomStream& random)
      : domain_(domain), settings_(settings), random_(random.Independent()) {}

  Value Estimate(SqmResult* result) {
    result_ = result;
    return Level(DomainSquare{}, 0, 0, nullptr, nullptr);
  }

 private:
  // The four quadrants of node `node` (square `square`) at `level`; `inherited` is the
  // parent's sample (point and value) when it is to be reused.
  Value Level(const DomainSquare& square, uint64_t node, int level, const Vec2* inherited_point,
              const Value* inherited_value) {
    std::array<Value, 4> values;
    std::array<Vec2, 4> points;
    const int reused = inherited_point ? square.QuadrantOf(*inherited_point) : -1;
    for (int q = 0; q < 4; ++q) {
      const uint64_t child = 4 * node + 1 + q;
      if (q == reused) {
        points[q] = *inherited_point;
        values[q] = *inherited_value;
        continue;
      }
      points[q] = square.Quadrant(q).Point(random_.Uniform2D(child));
      values[q] = domain_.Sample(child, points[q]);
      ++result_->samples;
    }
    if (level >= settings_.depth) return Domain::Average(values);
    const Rgb mean = domain_.Colour(Domain::Average(values));
    std::array<Value, 4> refined = values;
    for (int q = 0; q < 4; ++q) {
      if (ColourDifference(domain_.Colour(values[q]), mean) <= settings_.eps) continue;
      result_->refined = true;
      refined[q] =
          Level(square.Quadrant(q), 4 * node + 1 + q, level + 1,
                settings_.reuse ? &points[q] : nullptr, settings_.reuse ? &values[q] : nullptr);
    }
    return Domain::Average(refined);
  }

  Domain& domain_;
  SqmSettings settings_;
  // Independent whatever the sampler: node ids are not sequence indices, the quadrants
  // themselves stratify, and a reused parent sample must be uniform in its sub-quadrant.
  RandomStream random_;
  SqmResult* result_ = nullptr;
};

// The stratified quadrant method (SQM) over `domain`: the estimate, and in `result` the
// samples drawn and whether any quadrant was split.
template <QuadrantDomain Domain>
typename Domain::Value Sqm(Domain& domain, const SqmSettings& settings, const RandomStream& random,
                           SqmResult* result) {
  return StratifiedQuadrants<Domain>(domain, settings, random).Estimate(result);
}

}  // namespace adaptrace
