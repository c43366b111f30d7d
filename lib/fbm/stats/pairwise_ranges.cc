#include "fbm/stats/pairwise_ranges.h"

#include <atomic>
#include <cmath>
#include <limits>
#include <thread>

#include "fbm/core/error.h"

namespace fbm {
namespace {

// Per-marker gradients: Delta(n) for n = 1..N-1 (index n), with their norms; norm 0 marks a
// gradient that is undefined (a gap at n-1 or n) or of zero length, both excluded from D^c.
struct Gradients {
  std::vector<double> xyz;   // 3 per frame
  std::vector<double> norm;  // per frame, 0 when unusable
};

Gradients ComputeGradients(const Trajectories& t, int m, int lag) {
  const int n = t.NumFrames();
  Gradients g;
  g.xyz.assign(3 * static_cast<std::size_t>(n), 0.0);
  g.norm.assign(n, 0.0);
  const float* p = t.MarkerData(m);
  const std::uint8_t* v = t.MarkerValidity(m);
  for (int f = lag; f < n; ++f) {
    if (!v[f] || !v[f - lag]) continue;
    const int b = 3 * (f - lag);
    const double dx = double{p[3 * f]} - p[b], dy = double{p[3 * f + 1]} - p[b + 1], dz = double{p[3 * f + 2]} - p[b + 2];
    g.xyz[3 * f] = dx;
    g.xyz[3 * f + 1] = dy;
    g.xyz[3 * f + 2] = dz;
    g.norm[f] = std::sqrt(dx * dx + dy * dy + dz * dz);
  }
  return g;
}

}  // namespace

bool PairwiseRangeOptions::IsValid(std::string* error) const {
  auto levels_ok = [](double lo, double hi) { return lo >= 0 && lo < hi && hi <= 100; };
  if (gradient_lag_frames < 1) {
    *error = "gradient_lag_frames must be >= 1";
    return false;
  }
  if (!levels_ok(distance_low_percent, distance_high_percent)) {
    *error = "distance percentile levels must satisfy 0 <= low < high <= 100";
    return false;
  }
  if (!levels_ok(coherence_low_percent, coherence_high_percent)) {
    *error = "coherence percentile levels must satisfy 0 <= low < high <= 100";
    return false;
  }
  if (min_common_frames < 1) {
    *error = "min_common_frames must be at least 1";
    return false;
  }
  if (num_threads < 0) {
    *error = "num_threads must be >= 0";
    return false;
  }
  return true;
}

PairwiseRanges ComputePairwiseRanges(const PairwiseRangeOptions& o, const Trajectories& t) {
  std::string error;
  if (!o.IsValid(&error)) throw Error("pairwise ranges: " + error);
  const int M = t.NumMarkers(), N = t.NumFrames();
  PairwiseRanges r;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  r.distance_range = Eigen::MatrixXd::Constant(M, M, nan);
  r.coherence_range = Eigen::MatrixXd::Constant(M, M, nan);
  r.common_frames = Eigen::MatrixXi::Zero(M, M);
  r.gradient_frames = Eigen::MatrixXi::Zero(M, M);
  std::vector<Gradients> grads(M);
  for (int m = 0; m < M; ++m) grads[m] = ComputeGradients(t, m, o.gradient_lag_frames);

  std::vector<std::pair<int, int>> pairs;
  pairs.reserve(static_cast<std::size_t>(M) * (M > 0 ? M - 1 : 0) / 2);
  for (int a = 0; a < M; ++a) {
    for (int b = a + 1; b < M; ++b) pairs.emplace_back(a, b);
  }
  const bool sum_denominator = o.cosine == CosineDenominator::kSumOfNorms;
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    std::vector<double> de(N), dc(N);  // scratch, reused for every pair
    constexpr std::size_t kChunk = 8;
    while (true) {
      const std::size_t start = next.fetch_add(kChunk);
      if (start >= pairs.size()) return;
      for (std::size_t i = start; i < std::min(pairs.size(), start + kChunk); ++i) {
        const auto [a, b] = pairs[i];
        const float* pa = t.MarkerData(a);
        const float* pb = t.MarkerData(b);
        const std::uint8_t* va = t.MarkerValidity(a);
        const std::uint8_t* vb = t.MarkerValidity(b);
        const Gradients& ga = grads[a];
        const Gradients& gb = grads[b];
        std::size_t ne = 0, nc = 0;
        for (int f = 0; f < N; ++f) {
          if (!(va[f] & vb[f])) continue;
          const double dx = double{pa[3 * f]} - pb[3 * f], dy = double{pa[3 * f + 1]} - pb[3 * f + 1],
                       dz = double{pa[3 * f + 2]} - pb[3 * f + 2];
          de[ne++] = std::sqrt(dx * dx + dy * dy + dz * dz);
          const double na = ga.norm[f], nb = gb.norm[f];
          if (na > 0 && nb > 0) {
            const double dot = ga.xyz[3 * f] * gb.xyz[3 * f] + ga.xyz[3 * f + 1] * gb.xyz[3 * f + 1] +
                               ga.xyz[3 * f + 2] * gb.xyz[3 * f + 2];
            const double cosine = sum_denominator ? dot / (na + nb) : dot / (na * nb);
            dc[nc++] = 0.5 * (na + nb) * (1.0 - cosine);
          }
        }
        r.common_frames(a, b) = r.common_frames(b, a) = static_cast<int>(ne);
        r.gradient_frames(a, b) = r.gradient_frames(b, a) = static_cast<int>(nc);
        const auto min_frames = static_cast<std::size_t>(o.min_common_frames);
        if (ne < min_frames || nc < min_frames) continue;
        const double re = InterPercentileRange({de.data(), ne}, o.distance_low_percent, o.distance_high_percent, o.quantile);
        const double rc = InterPercentileRange({dc.data(), nc}, o.coherence_low_percent, o.coherence_high_percent, o.quantile);
        r.distance_range(a, b) = r.distance_range(b, a) = re;
        r.coherence_range(a, b) = r.coherence_range(b, a) = rc;
      }
    }
  };
  const int threads = o.num_threads > 0 ? o.num_threads : std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();

  for (int m = 0; m < M; ++m) {
    r.distance_range(m, m) = 0.0;
    r.coherence_range(m, m) = 0.0;
    r.common_frames(m, m) = t.NumValid(m);
  }
  for (const auto& [a, b] : pairs) {
    if (std::isnan(r.distance_range(a, b))) r.unknown_pairs.emplace_back(a, b);
  }
  return r;
}

}  // namespace fbm
