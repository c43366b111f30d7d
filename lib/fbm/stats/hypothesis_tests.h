#pragma once
// Tests for paired comparisons (`fbm sweep merge --pair-by`, the experiments), on Boost.Math's
// normal distribution; checked against SciPy 1.10 fixtures (tests/data/stats/).

#include <span>
#include <string>
#include <vector>

namespace fbm {

// Wilcoxon signed-rank test of the paired differences d (two-sided, H0: symmetric about 0).
// Zero differences are dropped (Wilcoxon's rule, scipy's zero_method = "wilcox"); the ranks of
// |d| are mid-ranks over ties. T = min(R+, R-). With at most `exact_max_n` non-zero differences
// and no ties among them the p-value is exact (the null distribution of R+ by counting the
// subsets of 1..n); otherwise the normal approximation with continuity correction (0.5 towards
// the mean) and the tie correction of the variance, n(n+1)(2n+1)/24 - sum(t^3 - t)/48, as
// scipy.stats.wilcoxon(d, correction=True, method="approx"). No non-zero difference: p = 1.
struct SignedRankResult {
  int n = 0;            // non-zero differences
  int zeros = 0;        // dropped
  double r_plus = 0.0, r_minus = 0.0, statistic = 0.0;  // statistic = min(R+, R-)
  double z = 0.0;       // the normal statistic (0 for the exact test)
  double p_value = 1.0;
  bool exact = false;
};
SignedRankResult WilcoxonSignedRank(std::span<const double> differences, int exact_max_n = 50);

// Holm's step-down adjustment of m p-values (Holm 1979): sorted ascending, p_(i) (m - i + 1)
// made monotone by a running maximum and capped at 1; returned in the input order. NaN stays NaN
// and does not count in m.
std::vector<double> HolmAdjust(std::span<const double> p_values);

}  // namespace fbm
