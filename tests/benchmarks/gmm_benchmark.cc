// Speed of the mixture fits: 1-D values from three Gaussians (a fixed seed), as many as the
// pairs of 1 000 markers.
#include <benchmark/benchmark.h>

#include <random>

#include "fbm/gmm/figueiredo_jain.h"
#include "fbm/gmm/mixture_fit.h"
#include "fbm/structure/auto_inference.h"

namespace {

Eigen::MatrixXd Values(int n) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> z;
  std::discrete_distribution<int> pick({0.3, 0.4, 0.3});
  const double mean[] = {2, 10, 25}, sd[] = {0.5, 1, 3};
  Eigen::MatrixXd x(1, n);
  for (int i = 0; i < n; ++i) {
    const int k = pick(rng);
    x(0, i) = mean[k] + sd[k] * z(rng);
  }
  return x;
}

void BM_FigueiredoJain1d(benchmark::State& state) {
  const Eigen::MatrixXd x = Values(static_cast<int>(state.range(0)));
  fbm::FigueiredoJainOptions o;
  o.kmax = static_cast<int>(state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(fbm::FitFigueiredoJain(o, x).message_length);
  state.counters["values"] = static_cast<double>(state.range(0));
  state.counters["kmax"] = static_cast<double>(state.range(1));
}
BENCHMARK(BM_FigueiredoJain1d)->Args({500000, 10})->Args({1225, 10})->Unit(benchmark::kMillisecond);

void BM_BicEm1d(benchmark::State& state) {
  const Eigen::MatrixXd x = Values(static_cast<int>(state.range(0)));
  const std::vector<double> v(x.data(), x.data() + x.size());
  fbm::MixtureFitOptions o;
  o.kmax = static_cast<int>(state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(fbm::FitMixture(o, v).log_likelihood);
}
BENCHMARK(BM_BicEm1d)->Args({1225, 6})->Args({8256, 6})->Args({80000, 6})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
