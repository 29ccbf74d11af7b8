// Speed of the default method on a whole file, and how it grows with the clip's length (the
// clip repeated 1, 4 and 16 times). Run: build/bench/keyfit_bench --benchmark_filter=Tolerance
#include <benchmark/benchmark.h>

#include <filesystem>

#include "keyfit/io/bvh.h"
#include "keyfit/reduce.h"

namespace keyfit {
namespace {

// The clip played `times` times in a row.
Clip repeated(const Clip& clip, int times) {
  Clip out = clip;
  out.frame_count = clip.frame_count * times;
  out.samples.clear();
  for (int c = 0; c < clip.channel_count(); ++c) {
    const auto channel = clip.channel(c);
    for (int t = 0; t < times; ++t)
      out.samples.insert(out.samples.end(), channel.begin(), channel.end());
  }
  return out;
}

void ToleranceWholeFile(benchmark::State& state, const char* name) {
  const std::filesystem::path path = std::filesystem::path(KEYFIT_MOCAP_DIR) / "bvh" / name;
  Result<Clip> read = bvh::read_file(path);
  if (!read) {
    state.SkipWithError(read.error().message.c_str());
    return;
  }
  const Clip clip = repeated(*read, static_cast<int>(state.range(0)));
  ReduceSettings options;
  options.threads = static_cast<int>(state.range(1));
  int keys = 0;
  for (auto _ : state) {
    Result<Reduction> fit = reduce(clip, options);
    keys = fit ? fit->keyed.key_count() : 0;
  }
  state.counters["frames"] = clip.frame_count;
  state.counters["keys"] = keys;
  state.SetItemsProcessed(state.iterations() * clip.frame_count);
}
BENCHMARK_CAPTURE(ToleranceWholeFile, cmu_01_01, "cmu_01_01.bvh")
    ->Args({1, 2})
    ->Args({4, 2})
    ->Args({16, 2})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace
}  // namespace keyfit
