#include "fbm/stats/quantile.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace fbm {
namespace {

// numpy's definitions, computed from a full sort: the independent reference.
double BruteForce(std::vector<double> v, double p, QuantileMethod m) {
  std::sort(v.begin(), v.end());
  const double h = (static_cast<double>(v.size()) - 1) * p / 100.0;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  const double frac = h - std::floor(h);
  switch (m) {
    case QuantileMethod::kLinear: return v[lo] + frac * (v[hi] - v[lo]);
    case QuantileMethod::kLower: return v[lo];
    case QuantileMethod::kHigher: return frac > 0 ? v[hi] : v[lo];
    case QuantileMethod::kNearest: return v[static_cast<std::size_t>(std::nearbyint(h))];
    case QuantileMethod::kMidpoint: return frac > 0 ? 0.5 * (v[lo] + v[hi]) : v[lo];
  }
  return NAN;
}

TEST(Percentile, AgreesWithFullSortForEveryMethod) {
  std::mt19937_64 rng(1);
  std::uniform_int_distribution<int> size(1, 300), small(0, 9);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<double> v(size(rng));
    const bool with_ties = trial % 3 == 0;
    for (double& x : v) x = with_ties ? small(rng) : normal(rng);
    for (auto m : {QuantileMethod::kLinear, QuantileMethod::kLower, QuantileMethod::kHigher, QuantileMethod::kNearest,
                   QuantileMethod::kMidpoint}) {
      for (double p : {0.0, 0.5, 1.0, 25.0, 50.0, 99.0, 99.5, 100.0}) {
        std::vector<double> w = v;
        ASSERT_DOUBLE_EQ(Percentile(w, p, m), BruteForce(v, p, m)) << QuantileMethodName(m) << " p=" << p;
      }
      for (auto [lo, hi] : {std::pair{0.5, 99.5}, std::pair{1.0, 99.0}, std::pair{50.0, 50.0}, std::pair{0.0, 100.0}}) {
        std::vector<double> w = v;
        ASSERT_NEAR(InterPercentileRange(w, lo, hi, m), BruteForce(v, hi, m) - BruteForce(v, lo, m), 1e-12);
      }
    }
  }
}

// Long series take a bracket from a sample of their values (and select on all of them when the
// sample misleads): the same value as the full sort, exactly, on values in no order, ties, sorted
// runs both ways, and a series built so that its evenly spaced sample is all zeros.
TEST(Percentile, LongSeriesAgreeWithFullSortExactly) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal;
  std::uniform_int_distribution<int> small(0, 9);
  for (std::size_t n : {8191u, 8192u, 8193u, 10000u, 90001u}) {
    const std::size_t stride = n / 1024;
    for (int kind = 0; kind < 5; ++kind) {
      std::vector<double> v(n);
      for (std::size_t i = 0; i < n; ++i) {
        switch (kind) {
          case 0: v[i] = normal(rng); break;
          case 1: v[i] = small(rng); break;
          case 2: v[i] = static_cast<double>(i); break;
          case 3: v[i] = -static_cast<double>(i); break;
          default: v[i] = i % stride == stride / 2 ? 0.0 : static_cast<double>(i); break;  // a misleading sample
        }
      }
      for (auto m : {QuantileMethod::kLinear, QuantileMethod::kLower, QuantileMethod::kHigher, QuantileMethod::kNearest,
                     QuantileMethod::kMidpoint}) {
        for (double p : {0.0, 0.5, 1.0, 10.0, 37.3, 50.0, 90.0, 99.0, 99.5, 100.0}) {
          std::vector<double> w = v;
          ASSERT_EQ(Percentile(w, p, m), BruteForce(v, p, m)) << "n " << n << " kind " << kind << " "
                                                              << QuantileMethodName(m) << " p=" << p;
        }
      }
    }
  }
}

TEST(Percentile, HandWorked) {
  std::vector<double> v = {4, 1, 3, 2};  // sorted 1 2 3 4; h = 3p/100
  EXPECT_DOUBLE_EQ(Percentile(v, 50), 2.5);
  EXPECT_DOUBLE_EQ(Percentile(v, 0), 1);
  EXPECT_DOUBLE_EQ(Percentile(v, 100), 4);
  EXPECT_DOUBLE_EQ(Percentile(v, 50, QuantileMethod::kLower), 2);
  EXPECT_DOUBLE_EQ(Percentile(v, 50, QuantileMethod::kHigher), 3);
  std::vector<double> one = {7};
  EXPECT_DOUBLE_EQ(InterPercentileRange(one, 0.5, 99.5), 0.0);
}

TEST(Percentile, MethodNamesRoundTrip) {
  for (auto m : {QuantileMethod::kLinear, QuantileMethod::kLower, QuantileMethod::kHigher, QuantileMethod::kNearest,
                 QuantileMethod::kMidpoint}) {
    EXPECT_EQ(ParseQuantileMethod(QuantileMethodName(m)), m);
  }
  EXPECT_FALSE(ParseQuantileMethod("median-unbiased").has_value());
}

}  // namespace
}  // namespace fbm
