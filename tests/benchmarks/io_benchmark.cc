// Reading speed: a generated float C3D of markers x frames, read from a file.
#include <unistd.h>

#include <benchmark/benchmark.h>

#include <random>

#include "fbm/io/c3d_reader.h"
#include "fbm/io/c3d_writer.h"
#include "fbm/io/file.h"

namespace {

fbm::Capture Generate(int markers, int frames) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 500.0);
  std::bernoulli_distribution gap(0.02);
  fbm::Capture cap;
  cap.rate_hz = 100;
  cap.points = fbm::Trajectories(markers, frames);
  for (int m = 0; m < markers; ++m) {
    cap.labels.push_back(std::to_string(m));
    cap.labels.back().insert(0, 1, 'M');
    for (int f = 0; f < frames; ++f) {
      if (!gap(rng)) cap.points.SetPosition(m, f, {n(rng), n(rng), n(rng)});
    }
  }
  return cap;
}

void BM_ReadC3dFloat(benchmark::State& state) {
  const int markers = static_cast<int>(state.range(0));
  const int frames = static_cast<int>(state.range(1));
  const std::string path = "/tmp/fbm_bench_" + std::to_string(::getpid()) + ".c3d";
  fbm::WriteC3d(Generate(markers, frames), path);
  for (auto _ : state) {
    fbm::Capture c = fbm::ReadC3d(path);
    benchmark::DoNotOptimize(c.points.MarkerData(0));
  }
  std::remove(path.c_str());
  state.counters["markers"] = markers;
  state.counters["frames"] = frames;
  state.counters["samples_per_s"] =
      benchmark::Counter(static_cast<double>(markers) * frames, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_ReadC3dFloat)->Args({100, 100000})->Args({50, 20000})->Unit(benchmark::kMillisecond);

void BM_EncodeC3dFloat(benchmark::State& state) {
  const fbm::Capture cap = Generate(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  for (auto _ : state) benchmark::DoNotOptimize(fbm::EncodeC3d(cap));
}
BENCHMARK(BM_EncodeC3dFloat)->Args({100, 100000})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
