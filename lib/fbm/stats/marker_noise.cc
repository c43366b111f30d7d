#include "fbm/stats/marker_noise.h"

#include <algorithm>
#include <cmath>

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
    for (auto m = static_cast<int>(begin); m < static_cast<int>(end); ++m) {
      const float* p = t.MarkerData(m);
      const std::uint8_t* valid = t.MarkerValidity(m);
      d.clear();
      int run = 0;  // consecutive valid frames ending at n
      for (int n = 0; n < N; ++n) {
        run = valid[n] ? run + 1 : 0;
        if (run <= k) continue;
        ++r.differences[m];
        for (int c = 0; c < 3; ++c) {
          double s = 0;
          for (int j = 0; j <= k; ++j) s += coeff[j] * p[3 * (n - j) + c];
          d.push_back(s);
        }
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
