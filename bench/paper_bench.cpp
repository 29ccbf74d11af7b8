// Speed of the paper's method: one segment's 6561-candidate search, and whole files.
// Run: build/bench/keyfit_bench --benchmark_filter=Paper
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <vector>

#include "keyfit/fit/paper.h"
#include "keyfit/io/bvh.h"
#include "keyfit/noise.h"
#include "keyfit/rotation.h"

namespace keyfit {
namespace {

void PaperSegmentCosts(benchmark::State& state, bool fast) {
  GaussianNoise gaussian(1);
  auto noise = [&gaussian] { return 0.3 * gaussian(); };
  const int length = static_cast<int>(state.range(0));
  // Four keys; the middle segment is searched, so both of its keys move in all 8 components.
  std::vector<double> values(3 * length + 1);
  for (std::size_t f = 0; f < values.size(); ++f)
    values[f] = 10 * std::sin(static_cast<double>(f) * 0.1) + noise();
  std::vector<Key> keys;
  for (int k = 0; k < 4; ++k) {
    const double slope = std::cos(k * length * 0.1);
    keys.push_back({static_cast<double>(k * length),
                    values[k * length],
                    {0.8 * length, slope * 0.8 * length},
                    {0.8 * length, slope * 0.8 * length}});
  }
  const PaperSteps steps{1.0, 0.5, 0.25 * length, 1.5};
  std::vector<double> costs(kPaperChoices * kPaperChoices);
  for (auto _ : state) {
    paper_segment_costs(values, keys, 1, steps, 0.05, fast, costs);
    benchmark::DoNotOptimize(costs.data());
  }
  state.SetItemsProcessed(state.iterations() * kPaperChoices * kPaperChoices);
}
BENCHMARK_CAPTURE(PaperSegmentCosts, fast, true)->Arg(8)->Arg(20)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(PaperSegmentCosts, direct, false)->Arg(8)->Arg(20)->Unit(benchmark::kMicrosecond);

void PaperWholeFile(benchmark::State& state, const char* name) {
  const std::filesystem::path path = std::filesystem::path(KEYFIT_MOCAP_DIR) / "bvh" / name;
  Result<Clip> clip = bvh::read_file(path);
  if (!clip) {
    state.SkipWithError(clip.error().message.c_str());
    return;
  }
  unwrap_rotations(*clip);
  PaperOptions options;
  options.threads = static_cast<int>(state.range(0));
  int keys = 0;
  for (auto _ : state) {
    const PaperClipFit fit = reduce_paper(*clip, options);
    keys = fit.keyed.key_count();
  }
  state.counters["keys"] = keys;
  state.counters["samples"] = static_cast<double>(clip->channel_count()) * clip->frame_count;
}
BENCHMARK_CAPTURE(PaperWholeFile, cmu_131_01, "cmu_131_01.bvh")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace
}  // namespace keyfit
