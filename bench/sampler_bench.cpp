// Cost of one sample under each sampler (RenderSettings::sampler), as the renderer draws
// them: a shading point's light stream derived from its pixel, then samples 0 .. N-1.
//
//   build/adaptrace_sampler_bench --benchmark_counters_tabular=true
//
// Uniform2D/<sampler>/<N>: ns per 2D sample (a shadow ray's point on the light, a lens or
//   film position), drawing samples 0 .. N-1 of 64 streams in turn.
// Uniform1D/<sampler>/<N>: the same for 1D samples (time).
// Lens2D/<sampler>/<N>: 2D samples of a padded domain (dimensions 2-3, the lens).
// Sampler indices: 0 independent, 1 stratified, 2 sobol.

#include <adaptrace/render/sample_streams.h>
#include <adaptrace/util/random.h>
#include <benchmark/benchmark.h>

#include <vector>

namespace adaptrace {
namespace {

constexpr SampleSequence kSequences[] = {SampleSequence::kIndependent, SampleSequence::kStratified,
                                         SampleSequence::kSobol};
const char* const kNames[] = {"independent", "stratified", "sobol"};

std::vector<RandomStream> LightStreams(SampleSequence sequence) {
  std::vector<RandomStream> out;
  for (int p = 0; p < 64; ++p)
    out.push_back(PixelStream(1, p, 0, sequence).Child(streams::kPath).Child(streams::kShadow));
  return out;
}

template <int kKind>  // 0: Uniform2D, 1: Uniform, 2: Uniform2D at dimension 2
void BM_Sample(benchmark::State& state) {
  const int sampler = static_cast<int>(state.range(0));
  const uint64_t n = static_cast<uint64_t>(state.range(1));
  const std::vector<RandomStream> streams = LightStreams(kSequences[sampler]);
  state.SetLabel(kNames[sampler]);
  uint64_t samples = 0;
  for (auto _ : state) {
    float acc = 0;
    for (const RandomStream& stream : streams) {
      for (uint64_t k = 0; k < n; ++k) {
        if constexpr (kKind == 0) {
          const Vec2 u = stream.Uniform2D(k);
          acc += u.x + u.y;
        } else if constexpr (kKind == 1) {
          acc += stream.Uniform(k);
        } else {
          const Vec2 u = stream.Uniform2D(k, 2);
          acc += u.x + u.y;
        }
      }
    }
    benchmark::DoNotOptimize(acc);
    samples += n * streams.size();
  }
  state.counters["ns_per_sample"] = benchmark::Counter(
      static_cast<double>(samples), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void Arguments(benchmark::internal::Benchmark* b) {
  for (int sampler = 0; sampler < 3; ++sampler)
    for (int n : {16, 256, 4096}) b->Args({sampler, n});
}

BENCHMARK(BM_Sample<0>)->Name("Uniform2D")->Apply(Arguments);
BENCHMARK(BM_Sample<1>)->Name("Uniform1D")->Apply(Arguments);
BENCHMARK(BM_Sample<2>)->Name("Lens2D")->Apply(Arguments);

}  // namespace
}  // namespace adaptrace

BENCHMARK_MAIN();
