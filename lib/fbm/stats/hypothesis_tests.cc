#include "fbm/stats/hypothesis_tests.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <boost/math/distributions/normal.hpp>

namespace fbm {

SignedRankResult WilcoxonSignedRank(std::span<const double> differences, int exact_max_n) {
  SignedRankResult r;
  std::vector<double> d;
  for (double x : differences) {
    if (std::isnan(x)) continue;
    if (x == 0.0) {
      ++r.zeros;
    } else {
      d.push_back(x);
    }
  }
  r.n = static_cast<int>(d.size());
  if (r.n == 0) return r;
  // Mid-ranks of |d|, and the tie groups' sizes.
  std::vector<int> order(d.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return std::abs(d[a]) < std::abs(d[b]); });
  std::vector<double> rank(d.size());
  double tie_term = 0.0;
  bool ties = false;
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && std::abs(d[order[j + 1]]) == std::abs(d[order[i]])) ++j;
    const double mid = (static_cast<double>(i) + static_cast<double>(j)) / 2.0 + 1.0;
    for (std::size_t k = i; k <= j; ++k) rank[order[k]] = mid;
    const double t = static_cast<double>(j - i + 1);
    if (t > 1) ties = true;
    tie_term += t * t * t - t;
    i = j + 1;
  }
  for (std::size_t i = 0; i < d.size(); ++i) (d[i] > 0 ? r.r_plus : r.r_minus) += rank[i];
  r.statistic = std::min(r.r_plus, r.r_minus);
  const double n = r.n;
  if (r.n <= exact_max_n && !ties) {
    // Null distribution of R+ (integer without ties): counts of subsets of {1..n} by their sum.
    const int max_sum = r.n * (r.n + 1) / 2;
    std::vector<double> count(static_cast<std::size_t>(max_sum) + 1, 0.0);
    count[0] = 1.0;
    for (int k = 1; k <= r.n; ++k) {
      for (int s = max_sum; s >= k; --s) count[s] += count[s - k];
    }
    const double total = std::ldexp(1.0, r.n);
    const int t = static_cast<int>(std::lround(r.statistic));
    // Two-sided: twice the tail at T = min(R+, R-), the distribution being symmetric.
    double tail = 0.0;
    for (int s = 0; s <= t; ++s) tail += count[s];
    r.p_value = std::min(1.0, 2.0 * tail / total);
    if (2 * t == max_sum) r.p_value = 1.0;
    r.exact = true;
    return r;
  }
  const double mean = n * (n + 1.0) / 4.0;
  const double variance = n * (n + 1.0) * (2.0 * n + 1.0) / 24.0 - tie_term / 48.0;
  if (!(variance > 0.0)) {
    r.p_value = 1.0;
    return r;
  }
  const double correction = r.statistic > mean ? 0.5 : (r.statistic < mean ? -0.5 : 0.0);
  r.z = (r.statistic - mean - correction) / std::sqrt(variance);
  const boost::math::normal_distribution<double> normal;
  r.p_value = std::min(1.0, 2.0 * boost::math::cdf(boost::math::complement(normal, std::abs(r.z))));
  return r;
}

std::vector<double> HolmAdjust(std::span<const double> p_values) {
  std::vector<double> out(p_values.size(), NAN);
  std::vector<int> order;
  for (std::size_t i = 0; i < p_values.size(); ++i) {
    if (!std::isnan(p_values[i])) order.push_back(static_cast<int>(i));
  }
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return p_values[a] < p_values[b]; });
  const double m = static_cast<double>(order.size());
  double running = 0.0;
  for (std::size_t i = 0; i < order.size(); ++i) {
    running = std::max(running, std::min(1.0, p_values[order[i]] * (m - static_cast<double>(i))));
    out[order[i]] = running;
  }
  return out;
}

}  // namespace fbm
