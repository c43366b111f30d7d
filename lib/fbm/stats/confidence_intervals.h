#pragma once
// Confidence intervals for the experiments and `fbm sweep merge`, on Boost.Math's distributions.
//
// Each is checked against SciPy 1.10 (`tests/data/stats/make_reference.py` wrote the fixtures):
//  - proportions: Wilson's score interval and the Clopper-Pearson ("exact") interval, as
//    scipy.stats.binomtest(k, n).proportion_ci(method = "wilson" / "exact");
//  - a quantile, distribution free: the order statistics whose ranks bracket the quantile with
//    at least the stated coverage under the binomial (no normal approximation);
//  - the mean (or any statistic of one sample) by bootstrap: the percentile interval, and the
//    bias-corrected and accelerated interval (BCa; Efron 1987, Efron & Tibshirani 1993 14.3 and
//    eq. 15.36), both reading the replicates' percentiles with numpy's linear definition as
//    scipy.stats.bootstrap does.

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

namespace fbm {

struct Interval {
  double low = 0.0, high = 0.0;
};

// Wilson score interval for the proportion k / n (0 <= k <= n, n >= 1) at `confidence`.
Interval WilsonInterval(int k, int n, double confidence = 0.95);

// Clopper-Pearson interval: the p whose binomial tails at k hold (1 - confidence) / 2 each
// (0 at k = 0, 1 at k = n).
Interval ClopperPearsonInterval(int k, int n, double confidence = 0.95);

// Distribution-free interval for the q-quantile (0 < q < 1) of the finite values of `values`:
// [x_(l), x_(u)] (1-based order statistics) with equal tails: for B ~ Binomial(n, q), the number
// of values below the quantile, l is the largest rank with P(B < l) <= (1 - confidence) / 2 and
// u the smallest with P(B >= u) <= (1 - confidence) / 2, so that P(l <= B < u) >= confidence.
// With too few values for a side (l = 0 or u = n + 1) that side is -inf or +inf. NaN for no
// finite value.
struct QuantileIntervalResult {
  Interval interval;
  int rank_low = 0, rank_high = 0;  // 1-based; 0 or n + 1 where unbounded
  double coverage = 0.0;            // P(rank_low <= B < rank_high)
};
QuantileIntervalResult QuantileConfidenceInterval(std::span<const double> values, double q, double confidence = 0.95);

// The replicates of a statistic over `resamples` bootstrap resamples of `values` (drawn with
// replacement by a std::mt19937_64 seeded with `seed`); the statistic is the mean unless given.
using SampleStatistic = std::function<double(std::span<const double>)>;
std::vector<double> BootstrapReplicates(std::span<const double> values, int resamples, std::uint64_t seed,
                                        const SampleStatistic& statistic = {});

// Percentile interval: the (1 -+ confidence) / 2 percentiles of the replicates.
Interval PercentileInterval(std::span<const double> replicates, double confidence = 0.95);

// BCa interval from the sample and its replicates. z0 from the share of replicates below the
// estimate (ties count half, as scipy), the acceleration from the jackknife. A sample whose
// values are all equal gives [value, value]; where z0 is infinite (the estimate outside every
// replicate) the interval is the percentile interval (`bca` false in the result).
struct BcaResult {
  Interval interval;
  double z0 = 0.0, acceleration = 0.0;
  double alpha_low = 0.0, alpha_high = 0.0;  // the percentile levels used (0-1)
  bool bca = true;
};
BcaResult BcaInterval(std::span<const double> values, std::span<const double> replicates, double confidence = 0.95,
                      const SampleStatistic& statistic = {});

// Mean of the finite values of v; NaN if none.
double FiniteMean(std::span<const double> v);

// The finite values of v, sorted.
std::vector<double> SortedFinite(std::span<const double> v);

}  // namespace fbm
