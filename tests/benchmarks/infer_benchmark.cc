// Speed of FBM inference: a rigid chain of markers x frames (10 segments x markers/10, 0.5 mm
// noise, 100 Hz), generated once from a fixed seed.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <thread>
#include <vector>

#include "fbm/structure/pipeline.h"
#include "fbm/synth/rigid_chain.h"
#include "tests/benchmarks/bare_pass.h"

namespace {

// A rigid chain at 100 Hz with 0.5 mm noise and 30 degree joint excursions.
fbm::Capture MakeChain(int segments, int markers_per_segment, double seconds, std::uint64_t seed) {
  fbm::synth::RigidChainOptions o;
  o.num_segments = segments;
  o.markers_per_segment = markers_per_segment;
  o.noise_mm = 0.5;
  o.amplitude_deg = 30;
  o.seconds = seconds;
  o.seed = seed;
  return fbm::synth::GenerateRigidChain(o);
}

const fbm::Capture& Chain(int markers, int frames) {
  static std::map<std::pair<int, int>, fbm::Capture> cache;
  auto it = cache.find({markers, frames});
  if (it == cache.end()) {
    it = cache.emplace(std::pair{markers, frames}, MakeChain(10, markers / 10, frames / 100.0, 42)).first;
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
  static const fbm::Capture c = MakeChain(43, 3, 40, 42);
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

// Issue 11's 400 x 30 000 (a 40 x 10 chain, 300 s at 100 Hz): fbm's pairwise ranges and the
// bare pass (bare_pass.h), each timed in every iteration on 2 threads; the counter `ratio` is
// fbm / bare.
const fbm::Capture& Chain400() {
  static const fbm::Capture c = MakeChain(40, 10, 300, 42);
  return c;
}

// range(0): 1 = R^E and R^c (the paper's method), 0 = R^E alone (`--method auto`; the bare pass
// is the least work R^E needs).
void BM_PairwiseVsBarePass(benchmark::State& state) {
  const fbm::Capture& c = Chain400();
  fbm::PairwiseRangeOptions o;
  o.num_threads = 2;
  o.coherence = state.range(0) == 1;
  const fbm::bench::BarePassData bare = fbm::bench::PrepareBarePass(c.points);
  double fbm_s = 0, bare_s = 0;
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(fbm::ComputePairwiseRanges(o, c.points).distance_range.sum());
    auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(fbm::bench::BarePass(bare, 2));
    auto t2 = std::chrono::steady_clock::now();
    fbm_s += std::chrono::duration<double>(t1 - t0).count();
    bare_s += std::chrono::duration<double>(t2 - t1).count();
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["fbm_s"] = fbm_s / n;
  state.counters["bare_s"] = bare_s / n;
  state.counters["ratio"] = fbm_s / bare_s;
}
BENCHMARK(BM_PairwiseVsBarePass)->ArgName("with_coherence")->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->Iterations(3);

// The sweep over markers M and frames N of issue 11 (rigid chains of M/8 segments x 8 markers,
// generated once per size): the pairwise statistics on 2 threads, with pair-frames per second and
// bytes of capture read per pair-frame. results/speed/ plots it (sweep.py).
void BM_PairwiseSweep(benchmark::State& state) {
  const int markers = static_cast<int>(state.range(0)), frames = static_cast<int>(state.range(1));
  const int segments = std::max(1, markers / 8);
  const fbm::Capture c = MakeChain(segments, markers / segments, frames / 100.0, 7);
  fbm::PairwiseRangeOptions o;
  o.num_threads = 2;
  for (auto _ : state) benchmark::DoNotOptimize(fbm::ComputePairwiseRanges(o, c.points).distance_range.sum());
  const double m = c.NumMarkers(), pair_frames = m * (m - 1) / 2.0 * c.NumFrames();
  state.counters["markers"] = m;
  state.counters["frames"] = c.NumFrames();
  state.counters["pair_frames"] = pair_frames;
  state.counters["pair_frames_per_s"] = benchmark::Counter(pair_frames, benchmark::Counter::kIsIterationInvariantRate);
  // The capture's bytes (3 floats and a validity byte per sample) over the pair-frames.
  state.counters["capture_bytes_per_pair_frame"] = m * c.NumFrames() * 13.0 / pair_frames;
}
BENCHMARK(BM_PairwiseSweep)
    ->ArgsProduct({{16, 64, 256, 1000}, {1000, 10000, 100000}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
