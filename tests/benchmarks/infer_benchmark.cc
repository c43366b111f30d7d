// Speed of FBM inference: a rigid chain of markers x frames (10 segments x markers/10, 0.5 mm
// noise, 100 Hz), generated once from a fixed seed.
#include <benchmark/benchmark.h>

#include <map>

#include "fbm/structure/pipeline.h"
#include "fbm/synth/rigid_chain.h"

namespace {

const fbm::Capture& Chain(int markers, int frames) {
  static std::map<std::pair<int, int>, fbm::Capture> cache;
  auto it = cache.find({markers, frames});
  if (it == cache.end()) {
    fbm::synth::RigidChainOptions o;
    o.num_segments = 10;
    o.markers_per_segment = markers / 10;
    o.noise_mm = 0.5;
    o.amplitude_deg = 30;
    o.seconds = frames / 100.0;
    o.seed = 42;
    it = cache.emplace(std::pair{markers, frames}, fbm::synth::GenerateRigidChain(o)).first;
  }
  return it->second;
}

void BM_InferFbm(benchmark::State& state) {
  const fbm::Capture& c = Chain(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  fbm::FbmOptions o;
  o.ranges.num_threads = static_cast<int>(state.range(2));
  for (auto _ : state) benchmark::DoNotOptimize(fbm::InferFbm(o, c).model.groups.size());
  state.counters["markers"] = static_cast<double>(state.range(0));
  state.counters["frames"] = static_cast<double>(state.range(1));
  state.counters["threads"] = static_cast<double>(state.range(2));
  const double pair_frames = state.range(0) * (state.range(0) - 1) / 2.0 * static_cast<double>(state.range(1));
  state.counters["pair_frames_per_s"] = benchmark::Counter(pair_frames, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_InferFbm)->Args({50, 20000, 2})->Args({50, 20000, 1})->Args({100, 20000, 2})->Unit(benchmark::kMillisecond);

// The two methods on the size, 129 markers x 4 000 frames (a 43-segment chain of 3
// markers); range(0): 0 paper, 1 auto. Compare the two rows' times: auto's budget is twice the
// paper's.
const fbm::Capture& Chain129() {
  static const fbm::Capture c = [] {
    fbm::synth::RigidChainOptions o;
    o.num_segments = 43;
    o.markers_per_segment = 3;
    o.noise_mm = 0.5;
    o.amplitude_deg = 30;
    o.seconds = 40;
    o.seed = 42;
    return fbm::synth::GenerateRigidChain(o);
  }();
  return c;
}

void BM_InferMethod(benchmark::State& state) {
  fbm::FbmOptions o;
  o.method = state.range(0) == 0 ? fbm::FbmMethod::kPaper : fbm::FbmMethod::kAuto;
  o.ranges.num_threads = 2;
  const fbm::Capture& c = Chain129();
  for (auto _ : state) benchmark::DoNotOptimize(fbm::InferFbm(o, c).model.groups.size());
  state.SetLabel(state.range(0) == 0 ? "paper" : "auto");
  state.counters["markers"] = c.NumMarkers();
  state.counters["frames"] = c.NumFrames();
}
BENCHMARK(BM_InferMethod)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_PairwiseRanges(benchmark::State& state) {
  const fbm::Capture& c = Chain(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  fbm::PairwiseRangeOptions o;
  o.num_threads = static_cast<int>(state.range(2));
  for (auto _ : state) benchmark::DoNotOptimize(fbm::ComputePairwiseRanges(o, c.points).distance_range.sum());
}
BENCHMARK(BM_PairwiseRanges)->Args({50, 20000, 2})->Args({50, 20000, 1})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
