#include "fbm/stats/quantile.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "fbm/stats/internal/counted_selection.h"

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

// Series of 64 to 8 192 values take their two percentiles by counting values below pivots: the
// same doubles as the full sort, on series made to mislead the pivots (trends, a far outlier,
// heavy tails, many equal values, two values, magnitudes near the double range where the
// interpolation overflows, subnormals), at the edges of that size range, for every method and
// pair of levels; values that are not finite go the other ways.
TEST(Percentile, RangesOfShorterSeriesAgreeWithFullSortExactly) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal;
  std::uniform_int_distribution<int> small(0, 9);
  auto same = [](double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0 || (std::isnan(x) && std::isnan(y)); };
  constexpr int kKinds = 14;
  for (std::size_t n : {63u, 64u, 65u, 100u, 127u, 300u, 450u, 601u, 1000u, 4097u, 8192u, 8193u}) {
    for (int kind = 0; kind < kKinds; ++kind) {
      std::vector<double> v(n);
      double walk = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const double z = normal(rng);
        switch (kind) {
          case 0: v[i] = z; break;
          case 1: v[i] = small(rng); break;                                     // ties
          case 2: v[i] = static_cast<double>(i); break;                          // sorted
          case 3: v[i] = -static_cast<double>(i) * 0.37; break;                  // reversed
          case 4: v[i] = walk += z; break;                                       // a trend
          case 5: v[i] = 2.5; break;                                             // all equal
          case 6: v[i] = small(rng) == 0 ? 1.0 : 0.0; break;                    // two values
          case 7: v[i] = z * std::exp(3.0 * normal(rng)); break;                // heavy tails
          case 8: v[i] = (i % 2 ? 1.0 : -1.0) * 1.7e308 * std::abs(std::tanh(z)); break;  // near the double range
          case 9: v[i] = z * 1e-310; break;                                      // subnormal
          case 10: v[i] = i == n / 3 ? 1e12 : z; break;                          // one far outlier
          case 11: v[i] = static_cast<double>(i % 17) + (i % 5 == 0 ? 0.5 : 0.0); break;  // a sawtooth
          case 12: v[i] = i < n / 5 ? 7.0 : z; break;                            // a tie group at the lower ranks
          default: v[i] = i == 5 ? INFINITY : i == 9 ? -INFINITY : z; break;     // not finite
        }
      }
      for (auto m : {QuantileMethod::kLinear, QuantileMethod::kLower, QuantileMethod::kHigher, QuantileMethod::kNearest,
                     QuantileMethod::kMidpoint}) {
        for (auto [lo, hi] : {std::pair{0.0, 100.0}, std::pair{0.5, 99.5}, std::pair{1.0, 99.0}, std::pair{10.0, 90.0},
                              std::pair{25.0, 75.0}, std::pair{50.0, 50.0}, std::pair{0.0, 10.0}, std::pair{90.0, 100.0},
                              std::pair{37.3, 62.7}}) {
          if (kind == kKinds - 1 && (lo == 0.0 || hi == 100.0)) continue;  // the reference's 0 x inf at the infinities
          std::vector<double> w = v;
          const double got = InterPercentileRange(w, lo, hi, m), want = BruteForce(v, hi, m) - BruteForce(v, lo, m);
          ASSERT_TRUE(same(got, want)) << "n " << n << " kind " << kind << " " << QuantileMethodName(m) << " " << lo << "-" << hi
                                       << ": " << got << " against " << want;
        }
      }
    }
  }
}

// Order statistics by counting, for one pair of ranks and for two, against a full sort to the
// bit: every rank of series of 64-300 values and some of 8 192 (trends, many ties, all equal, a
// far outlier, values of both signs), adjacent ranks and a rank alone, the values left in their
// order; refused outside 64-8 192 values or with a value that is not finite.
TEST(CountedOrderStatistics, EveryRankAgreesWithFullSort) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> z;
  std::uniform_int_distribution<int> coarse(-4, 4);
  for (std::size_t n : {std::size_t{64}, std::size_t{65}, std::size_t{127}, std::size_t{300}, std::size_t{8192}}) {
    for (int kind = 0; kind < 5; ++kind) {
      std::vector<double> v(n);
      double walk = 0;
      for (std::size_t i = 0; i < n; ++i) {
        walk += z(rng);
        v[i] = kind == 0 ? walk : kind == 1 ? coarse(rng) : kind == 2 ? 7.5 : kind == 3 ? z(rng) : -1e3 * z(rng);
      }
      if (kind == 3) v[n / 3] = 1e300;
      std::vector<double> sorted = v;
      std::sort(sorted.begin(), sorted.end());
      const std::vector<double> before = v;
      const std::size_t step = n > 300 ? 97 : 1;
      for (std::size_t a = 0; a < n; a += step) {
        for (std::size_t b : {a, std::min(a + 1, n - 1)}) {
          const internal::RankPair one[1] = {{a, b}};
          double xa[2], xb[2];
          ASSERT_TRUE(internal::CountedOrderStatistics(v, one, xa, xb));
          EXPECT_EQ(xa[0], sorted[a]) << n << " values, kind " << kind << ", rank " << a;
          EXPECT_EQ(xb[0], sorted[b]) << n << " values, kind " << kind << ", rank " << b;
          const std::size_t c = (a * 7 + 3) % n, d = std::min(c + 1, n - 1);
          const internal::RankPair two[2] = {{a, b}, {c, d}};
          ASSERT_TRUE(internal::CountedOrderStatistics(v, two, xa, xb));
          EXPECT_EQ(xa[0], sorted[a]);
          EXPECT_EQ(xb[0], sorted[b]);
          EXPECT_EQ(xa[1], sorted[c]) << n << " values, kind " << kind << ", rank " << c;
          EXPECT_EQ(xb[1], sorted[d]);
        }
      }
      EXPECT_EQ(v, before);
    }
  }
  const internal::RankPair ranks[1] = {{10, 11}};
  double xa[1], xb[1];
  EXPECT_FALSE(internal::CountedOrderStatistics(std::vector<double>(63, 1.0), ranks, xa, xb));
  EXPECT_FALSE(internal::CountedOrderStatistics(std::vector<double>(8193, 1.0), ranks, xa, xb));
  std::vector<double> with_nan(100, 1.0), with_inf(100, 1.0);
  with_nan[50] = NAN;
  with_inf[3] = INFINITY;
  EXPECT_FALSE(internal::CountedOrderStatistics(with_nan, ranks, xa, xb));
  EXPECT_FALSE(internal::CountedOrderStatistics(with_inf, ranks, xa, xb));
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
