#include "fbm/stats/confidence_intervals.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <boost/math/distributions/binomial.hpp>
#include <boost/math/distributions/normal.hpp>

#include "fbm/core/error.h"
#include "fbm/stats/quantile.h"

namespace fbm {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void CheckConfidence(double confidence) {
  FBM_CHECK(confidence > 0.0 && confidence < 1.0);
}

// The standard normal quantile; +-inf at 0 and 1.
double NormalQuantile(double p) {
  if (!(p > 0.0)) return -kInf;
  if (!(p < 1.0)) return kInf;
  return boost::math::quantile(boost::math::normal_distribution<double>(), p);
}

double NormalCdf(double z) {
  if (std::isinf(z)) return z > 0 ? 1.0 : 0.0;
  return boost::math::cdf(boost::math::normal_distribution<double>(), z);
}

double Mean(std::span<const double> v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

// numpy's linear percentile of the replicates (p in [0, 100]).
double LinearPercentile(std::span<const double> replicates, double p) {
  std::vector<double> copy(replicates.begin(), replicates.end());
  return Percentile(copy, std::clamp(p, 0.0, 100.0), QuantileMethod::kLinear);
}

}  // namespace

Interval WilsonInterval(int k, int n, double confidence) {
  CheckConfidence(confidence);
  if (n <= 0 || k < 0 || k > n) return {NAN, NAN};
  const double z = NormalQuantile(0.5 + confidence / 2.0), p = static_cast<double>(k) / n;
  const double denominator = 1.0 + z * z / n;
  const double centre = (p + z * z / (2.0 * n)) / denominator;
  const double half = z * std::sqrt(p * (1.0 - p) / n + z * z / (4.0 * n * n)) / denominator;
  // At k = 0 and k = n the bounds are 0 and 1 exactly (the formula's rounding would not say so).
  return {k == 0 ? 0.0 : std::max(0.0, centre - half), k == n ? 1.0 : std::min(1.0, centre + half)};
}

Interval ClopperPearsonInterval(int k, int n, double confidence) {
  CheckConfidence(confidence);
  if (n <= 0 || k < 0 || k > n) return {NAN, NAN};
  using boost::math::binomial_distribution;
  const double tail = (1.0 - confidence) / 2.0;
  const double low = k == 0 ? 0.0 : binomial_distribution<double>::find_lower_bound_on_p(n, k, tail);
  const double high = k == n ? 1.0 : binomial_distribution<double>::find_upper_bound_on_p(n, k, tail);
  return {low, high};
}

std::vector<double> SortedFinite(std::span<const double> v) {
  std::vector<double> out;
  out.reserve(v.size());
  for (double x : v) {
    if (std::isfinite(x)) out.push_back(x);
  }
  std::sort(out.begin(), out.end());
  return out;
}

double FiniteMean(std::span<const double> v) {
  double sum = 0.0;
  int n = 0;
  for (double x : v) {
    if (!std::isfinite(x)) continue;
    sum += x;
    ++n;
  }
  return n > 0 ? sum / n : NAN;
}

QuantileIntervalResult QuantileConfidenceInterval(std::span<const double> values, double q, double confidence) {
  CheckConfidence(confidence);
  FBM_CHECK(q > 0.0 && q < 1.0);
  const std::vector<double> x = SortedFinite(values);
  QuantileIntervalResult r;
  if (x.empty()) {
    r.interval = {NAN, NAN};
    return r;
  }
  const int n = static_cast<int>(x.size());
  const boost::math::binomial_distribution<double> b(n, q);
  const double tail = (1.0 - confidence) / 2.0;
  // P(B < l) = cdf(l - 1): the largest l in 0..n with cdf(l - 1) <= tail (l = 0 always qualifies).
  int l = 0;
  while (l + 1 <= n && boost::math::cdf(b, l) <= tail) ++l;
  // P(B >= u) = 1 - cdf(u - 1): the smallest u in 1..n + 1 with that tail <= tail.
  int u = n + 1;
  while (u - 1 >= 1 && boost::math::cdf(boost::math::complement(b, u - 2)) <= tail) --u;
  r.rank_low = l;
  r.rank_high = u;
  const double below_l = l == 0 ? 0.0 : boost::math::cdf(b, l - 1);
  const double from_u = u == n + 1 ? 0.0 : boost::math::cdf(boost::math::complement(b, u - 1));
  r.coverage = 1.0 - below_l - from_u;
  r.interval = {l == 0 ? -kInf : x[l - 1], u == n + 1 ? kInf : x[u - 1]};
  return r;
}

std::vector<double> BootstrapReplicates(std::span<const double> values, int resamples, std::uint64_t seed,
                                        const SampleStatistic& statistic) {
  FBM_CHECK(resamples >= 1);
  if (values.empty()) return std::vector<double>(static_cast<std::size_t>(resamples), NAN);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, values.size() - 1);
  std::vector<double> out(static_cast<std::size_t>(resamples));
  std::vector<double> sample(values.size());
  for (double& r : out) {
    if (statistic) {
      for (double& s : sample) s = values[pick(rng)];
      r = statistic(sample);
    } else {
      double sum = 0.0;
      for (std::size_t i = 0; i < values.size(); ++i) sum += values[pick(rng)];
      r = sum / static_cast<double>(values.size());
    }
  }
  return out;
}

Interval PercentileInterval(std::span<const double> replicates, double confidence) {
  CheckConfidence(confidence);
  if (replicates.empty()) return {NAN, NAN};
  const double tail = 50.0 * (1.0 - confidence);
  return {LinearPercentile(replicates, tail), LinearPercentile(replicates, 100.0 - tail)};
}

BcaResult BcaInterval(std::span<const double> values, std::span<const double> replicates, double confidence,
                      const SampleStatistic& statistic) {
  CheckConfidence(confidence);
  BcaResult r;
  if (values.empty() || replicates.empty()) {
    r.interval = {NAN, NAN};
    r.bca = false;
    return r;
  }
  const auto stat = [&](std::span<const double> v) { return statistic ? statistic(v) : Mean(v); };
  const double estimate = stat(values);
  if (std::all_of(values.begin(), values.end(), [&](double v) { return v == values[0]; })) {
    r.interval = {values[0], values[0]};
    r.alpha_low = r.alpha_high = 0.5;
    return r;
  }
  // Bias correction: the share of replicates below the estimate, ties counted half.
  double below = 0.0;
  for (double t : replicates) below += (t < estimate ? 1.0 : 0.0) + (t <= estimate ? 1.0 : 0.0);
  r.z0 = NormalQuantile(below / (2.0 * static_cast<double>(replicates.size())));
  // Acceleration from the jackknife: U_i = (n - 1)(mean of theta_(i) - theta_(i)).
  const std::size_t n = values.size();
  std::vector<double> jack(n);
  if (statistic) {
    std::vector<double> rest(n - 1);
    for (std::size_t i = 0; i < n; ++i) {
      std::copy(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(i), rest.begin());
      std::copy(values.begin() + static_cast<std::ptrdiff_t>(i) + 1, values.end(), rest.begin() + static_cast<std::ptrdiff_t>(i));
      jack[i] = statistic(rest);
    }
  } else {
    double sum = 0.0;
    for (double v : values) sum += v;
    for (std::size_t i = 0; i < n; ++i) jack[i] = (sum - values[i]) / static_cast<double>(n - 1);
  }
  const double jack_mean = Mean(jack);
  double num = 0.0, den = 0.0;
  for (double t : jack) {
    const double u = static_cast<double>(n - 1) * (jack_mean - t);
    num += u * u * u;
    den += u * u;
  }
  const double nd = static_cast<double>(n);
  r.acceleration = den > 0.0 ? (num / (nd * nd * nd)) / (6.0 * std::pow(den / (nd * nd), 1.5)) : 0.0;
  const double z_alpha = NormalQuantile((1.0 - confidence) / 2.0);
  const auto level = [&](double z) {
    const double sum = r.z0 + z;
    return NormalCdf(r.z0 + sum / (1.0 - r.acceleration * sum));
  };
  if (std::isfinite(r.z0)) {
    r.alpha_low = level(z_alpha);
    r.alpha_high = level(-z_alpha);
  }
  if (!std::isfinite(r.z0) || !std::isfinite(r.alpha_low) || !std::isfinite(r.alpha_high)) {
    r.bca = false;
    r.alpha_low = (1.0 - confidence) / 2.0;
    r.alpha_high = 1.0 - r.alpha_low;
  }
  r.interval = {LinearPercentile(replicates, 100.0 * r.alpha_low), LinearPercentile(replicates, 100.0 * r.alpha_high)};
  return r;
}

}  // namespace fbm
