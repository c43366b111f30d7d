#include "fbm/stats/marker_noise.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "fbm/core/error.h"
#include "fbm/core/internal/parallel.h"
#include "fbm/stats/quantile.h"

namespace fbm {
namespace {

double Binomial(int n, int k) {
  double c = 1;
  for (int j = 1; j <= k; ++j) c = c * (n - k + j) / j;
  return c;
}

// The k-th differences sum_j coeff[j] p(n - j) of one coordinate c at frames [begin, end) (each
// with frames n - K .. n valid) into out, j in order from 0 as the sum is written: K a constant,
// so that the sum unrolls and the loop over frames vectorises.
template <int K>
double* Differences(const float* p, int c, int begin, int end, const double* coeff, double* out) {
  for (int n = begin; n < end; ++n) {
    double s = 0;
    for (int j = 0; j <= K; ++j) s += coeff[j] * p[3 * (n - j) + c];
    *out++ = s;
  }
  return out;
}

double* DifferencesOfOrder(int k, const float* p, int c, int begin, int end, const double* coeff, double* out) {
  switch (k) {
    case 1: return Differences<1>(p, c, begin, end, coeff, out);
    case 2: return Differences<2>(p, c, begin, end, coeff, out);
    case 3: return Differences<3>(p, c, begin, end, coeff, out);
    case 4: return Differences<4>(p, c, begin, end, coeff, out);
    case 5: return Differences<5>(p, c, begin, end, coeff, out);
    default: return Differences<6>(p, c, begin, end, coeff, out);
  }
}

// 1.4826 x the median absolute deviation: the sd of a normal sample, robust to outliers.
double RobustSd(std::vector<double>& v) {
  const double med = Percentile(v, 50.0);
  for (double& x : v) x = std::abs(x - med);
  return 1.482602218505602 * Percentile(v, 50.0);
}

}  // namespace

bool MarkerNoiseOptions::IsValid(std::string* error) const {
  if (difference_order < 1 || difference_order > 6) {
    *error = "marker noise: difference_order must be in 1..6";
    return false;
  }
  if (min_differences < 1) {
    *error = "marker noise: min_differences must be >= 1";
    return false;
  }
  if (num_threads < 0) {
    *error = "marker noise: num_threads must be >= 0";
    return false;
  }
  return true;
}

MarkerNoise EstimateMarkerNoise(const MarkerNoiseOptions& options, const Trajectories& t) {
  std::string error;
  if (!options.IsValid(&error)) throw Error(error);
  const int k = options.difference_order;
  std::vector<double> coeff(static_cast<std::size_t>(k) + 1);
  for (int j = 0; j <= k; ++j) coeff[j] = ((j % 2) ? -1.0 : 1.0) * Binomial(k, j);
  const double scale = std::sqrt(Binomial(2 * k, k));
  const int M = t.NumMarkers(), N = t.NumFrames();
  MarkerNoise r;
  r.sigma_mm.assign(M, NAN);
  r.differences.assign(M, 0);
  // Each marker on its own (its differences in a buffer of the thread's).
  internal::ParallelFor(static_cast<std::size_t>(M), [&](std::size_t begin, std::size_t end) {
    std::vector<double> d;
    std::vector<std::pair<int, int>> runs;
    for (auto m = static_cast<int>(begin); m < static_cast<int>(end); ++m) {
      const float* p = t.MarkerData(m);
      const std::uint8_t* valid = t.MarkerValidity(m);
      // The runs of valid frames; a frame n whose frames n - k .. n are all valid has a
      // difference (the medians below do not depend on the order in which they are kept).
      runs.clear();
      for (int n = 0; n < N;) {
        if (!valid[n]) {
          ++n;
          continue;
        }
        const int first = n;
        while (n < N && valid[n]) ++n;
        if (n - first > k) runs.emplace_back(first + k, n), r.differences[m] += n - first - k;
      }
      d.resize(3 * static_cast<std::size_t>(r.differences[m]));
      double* out = d.data();
      for (int c = 0; c < 3; ++c) {
        for (const auto& [from, to] : runs) out = DifferencesOfOrder(k, p, c, from, to, coeff.data(), out);
      }
      if (r.differences[m] >= options.min_differences) r.sigma_mm[m] = RobustSd(d) / scale;
    }
  }, 1, static_cast<unsigned>(std::max(0, options.num_threads)));
  std::vector<double> finite;
  for (double s : r.sigma_mm) {
    if (std::isfinite(s)) finite.push_back(s);
  }
  r.median_sigma_mm = finite.empty() ? NAN : Percentile(finite, 50.0);
  return r;
}

}  // namespace fbm
