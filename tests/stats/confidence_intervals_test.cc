// The experiment statistics against SciPy 1.10 (fixtures/make_scipy_reference.py) and against
// independent computations (exact binomial sums, brute-force enumeration).
#include <cmath>
#include <fstream>
#include <numeric>
#include <random>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "fbm/stats/confidence_intervals.h"
#include "fbm/stats/hypothesis_tests.h"

namespace fbm {
namespace {

const nlohmann::json& Reference() {
  static const nlohmann::json j = [] {
    std::ifstream in(std::string(FBM_TEST_SOURCE_DIR) + "/tests/stats/fixtures/scipy_reference.json");
    EXPECT_TRUE(in.good());
    return nlohmann::json::parse(in);
  }();
  return j;
}

std::vector<double> Doubles(const nlohmann::json& j) { return j.get<std::vector<double>>(); }

TEST(ProportionIntervals, MatchScipyBinomtest) {
  for (const auto& c : Reference()["proportions"]) {
    const int k = c["k"], n = c["n"];
    const double level = c["confidence"];
    const Interval w = WilsonInterval(k, n, level), cp = ClopperPearsonInterval(k, n, level);
    SCOPED_TRACE(std::to_string(k) + "/" + std::to_string(n));
    EXPECT_NEAR(w.low, c["wilson"][0].get<double>(), 1e-12);
    EXPECT_NEAR(w.high, c["wilson"][1].get<double>(), 1e-12);
    EXPECT_NEAR(cp.low, c["clopper_pearson"][0].get<double>(), 1e-10);
    EXPECT_NEAR(cp.high, c["clopper_pearson"][1].get<double>(), 1e-10);
  }
}

// log C(n, k) p^k (1 - p)^(n - k), summed over a range of k: the binomial without Boost.
double BinomialMass(int n, double p, int from, int to) {
  double s = 0.0;
  for (int k = std::max(from, 0); k <= std::min(to, n); ++k) {
    s += std::exp(std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0) + k * std::log(p) +
                  (n - k) * std::log1p(-p));
  }
  return s;
}

TEST(QuantileInterval, RanksMatchScipyAndCoverIndependently) {
  for (const auto& c : Reference()["quantile_ranks"]) {
    const int n = c["n"];
    const double q = c["q"], level = c["confidence"];
    std::vector<double> x(n);
    std::iota(x.begin(), x.end(), 1.0);  // x_(i) = i
    std::shuffle(x.begin(), x.end(), std::mt19937(n));
    const QuantileIntervalResult r = QuantileConfidenceInterval(x, q, level);
    SCOPED_TRACE("n " + std::to_string(n) + " q " + std::to_string(q));
    EXPECT_EQ(r.rank_low, c["rank_low"].get<int>());
    EXPECT_EQ(r.rank_high, c["rank_high"].get<int>());
    EXPECT_NEAR(r.coverage, c["coverage"].get<double>(), 1e-9);
    // The values at the ranks, and the coverage from a sum of binomial terms.
    if (r.rank_low >= 1) {
      EXPECT_EQ(r.interval.low, r.rank_low);
    } else {
      EXPECT_TRUE(std::isinf(r.interval.low));
    }
    if (r.rank_high <= n) {
      EXPECT_EQ(r.interval.high, r.rank_high);
    } else {
      EXPECT_TRUE(std::isinf(r.interval.high));
    }
    EXPECT_NEAR(r.coverage, BinomialMass(n, q, r.rank_low, r.rank_high - 1), 1e-9);
    EXPECT_GE(r.coverage, level - 1e-12);
    // Equal tails, each as small as it can be: one rank further in would exceed the tail.
    const double tail = (1 - level) / 2;
    if (r.rank_low < n) {
      EXPECT_GT(BinomialMass(n, q, 0, r.rank_low), tail);
    }
    if (r.rank_high > 1) {
      EXPECT_GT(BinomialMass(n, q, r.rank_high - 1, n), tail);
    }
  }
}

TEST(QuantileInterval, IgnoresNonFiniteValuesAndIsNanWhenEmpty) {
  const std::vector<double> none = {NAN, INFINITY};
  EXPECT_TRUE(std::isnan(QuantileConfidenceInterval(none, 0.5).interval.low));
  std::vector<double> x(100);
  std::iota(x.begin(), x.end(), 0.0);
  std::vector<double> with_nan = x;
  with_nan.push_back(NAN);
  EXPECT_EQ(QuantileConfidenceInterval(x, 0.5).interval.low, QuantileConfidenceInterval(with_nan, 0.5).interval.low);
}

TEST(BcaInterval, MatchesScipyGivenTheSameReplicates) {
  for (const auto& c : Reference()["bca_mean"]) {
    const std::vector<double> x = Doubles(c["values"]), reps = Doubles(c["replicates"]);
    for (const auto& l : c["levels"]) {
      SCOPED_TRACE(c["name"].get<std::string>());
      const BcaResult r = BcaInterval(x, reps, l["confidence"]);
      EXPECT_TRUE(r.bca);
      EXPECT_NEAR(r.z0, l["z0"].get<double>(), 1e-12);
      EXPECT_NEAR(r.acceleration, l["acceleration"].get<double>(), 1e-12);
      EXPECT_NEAR(r.alpha_low, l["alpha_low"].get<double>(), 1e-12);
      EXPECT_NEAR(r.alpha_high, l["alpha_high"].get<double>(), 1e-12);
      EXPECT_NEAR(r.interval.low, l["interval"][0].get<double>(), 1e-12);
      EXPECT_NEAR(r.interval.high, l["interval"][1].get<double>(), 1e-12);
    }
  }
}

TEST(BcaInterval, OwnResamplingAgreesWithScipyBootstrapWithinMonteCarloError) {
  for (const auto& c : Reference()["bca_mean"]) {
    const std::vector<double> x = Doubles(c["values"]);
    const std::vector<double> reps = BootstrapReplicates(x, 20000, 11);
    double sd = 0.0;
    const double m = FiniteMean(reps);
    for (double r : reps) sd += (r - m) * (r - m);
    sd = std::sqrt(sd / reps.size());
    for (const auto& l : c["levels"]) {
      SCOPED_TRACE(c["name"].get<std::string>());
      const BcaResult r = BcaInterval(x, reps, l["confidence"]);
      // scipy's own endpoints over 5 seeds (the bootstrap distribution of 5 values is discrete, and
      // an endpoint flips between neighbouring atoms): fbm's within their range, give or take a
      // twentieth of the replicates' spread.
      for (const char* side : {"low", "high"}) {
        const std::vector<double> s = Doubles(l[std::string("scipy_bootstrap_20000_") + side]);
        const double v = side[0] == 'l' ? r.interval.low : r.interval.high;
        EXPECT_GE(v, *std::min_element(s.begin(), s.end()) - 0.05 * sd) << side;
        EXPECT_LE(v, *std::max_element(s.begin(), s.end()) + 0.05 * sd) << side;
      }
    }
  }
}

TEST(BcaInterval, DegenerateSamples) {
  const std::vector<double> same(10, 0.7);
  const BcaResult r = BcaInterval(same, BootstrapReplicates(same, 100, 1));
  EXPECT_EQ(r.interval.low, 0.7);
  EXPECT_EQ(r.interval.high, 0.7);
  // The estimate below every replicate: z0 is -inf, the percentile interval is used.
  const std::vector<double> x = {0.0, 1.0};
  const std::vector<double> reps = {0.6, 0.7, 0.9};
  const BcaResult p = BcaInterval(x, reps);
  EXPECT_FALSE(p.bca);
  EXPECT_DOUBLE_EQ(p.interval.low, PercentileInterval(reps).low);
}

TEST(PercentileInterval, IsNumpysLinearPercentile) {
  const std::vector<double> reps = {5, 1, 4, 2, 3};  // sorted 1..5: 2.5 % at h = 0.1
  const Interval i = PercentileInterval(reps);
  EXPECT_DOUBLE_EQ(i.low, 1.1);
  EXPECT_DOUBLE_EQ(i.high, 4.9);
}

TEST(BootstrapReplicates, AreSeededMeansAndAStatisticCanBeGiven) {
  const std::vector<double> x = {1, 2, 3, 4, 10};
  const auto a = BootstrapReplicates(x, 50, 3), b = BootstrapReplicates(x, 50, 3);
  EXPECT_EQ(a, b);
  const auto max = BootstrapReplicates(x, 50, 3, [](std::span<const double> v) { return *std::max_element(v.begin(), v.end()); });
  for (double m : max) EXPECT_TRUE(m == 1 || m == 2 || m == 3 || m == 4 || m == 10);
  for (double m : a) EXPECT_TRUE(m >= 1 && m <= 10);
}

// Brute force: the two-sided exact p of the signed-rank test by enumerating all 2^n sign patterns.
double BruteForceSignedRankP(const std::vector<double>& d) {
  std::vector<double> a;
  for (double x : d) a.push_back(std::abs(x));
  std::vector<int> order(a.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int i, int j) { return a[i] < a[j]; });
  std::vector<int> rank(a.size());
  for (std::size_t i = 0; i < order.size(); ++i) rank[order[i]] = static_cast<int>(i) + 1;
  const int n = static_cast<int>(d.size()), total = n * (n + 1) / 2;
  int observed = 0;
  for (int i = 0; i < n; ++i) observed += d[i] > 0 ? rank[i] : 0;
  const int t = std::min(observed, total - observed);
  long below = 0;
  for (long mask = 0; mask < (1L << n); ++mask) {
    int s = 0;
    for (int i = 0; i < n; ++i) s += (mask >> i & 1) ? i + 1 : 0;
    below += s <= t;
  }
  return std::min(1.0, 2.0 * static_cast<double>(below) / static_cast<double>(1L << n));
}

TEST(WilcoxonSignedRank, MatchesScipy) {
  for (const auto& c : Reference()["wilcoxon"]) {
    SCOPED_TRACE(c["name"].get<std::string>());
    const SignedRankResult r = WilcoxonSignedRank(Doubles(c["differences"]));
    EXPECT_EQ(r.exact, c["method"] == "exact");
    EXPECT_DOUBLE_EQ(r.statistic, c["statistic"].get<double>());
    EXPECT_NEAR(r.p_value, c["p_value"].get<double>(), 1e-12 + 1e-9 * c["p_value"].get<double>());
  }
}

TEST(WilcoxonSignedRank, ExactMatchesEnumeration) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal(0.2, 1.0);
  for (int n : {1, 2, 5, 9, 14}) {
    std::vector<double> d(n);
    for (double& x : d) x = normal(rng);
    const SignedRankResult r = WilcoxonSignedRank(d);
    ASSERT_TRUE(r.exact);
    EXPECT_NEAR(r.p_value, BruteForceSignedRankP(d), 1e-14) << n;
  }
}

TEST(WilcoxonSignedRank, NoNonZeroDifferenceIsNoEvidence) {
  const std::vector<double> zeros(8, 0.0);
  const SignedRankResult r = WilcoxonSignedRank(zeros);
  EXPECT_EQ(r.n, 0);
  EXPECT_EQ(r.zeros, 8);
  EXPECT_EQ(r.p_value, 1.0);
}

TEST(HolmAdjust, MatchesItsDefinition) {
  for (const auto& c : Reference()["holm"]) {
    const std::vector<double> adj = HolmAdjust(Doubles(c["p"]));
    const std::vector<double> want = Doubles(c["adjusted"]);
    ASSERT_EQ(adj.size(), want.size());
    for (std::size_t i = 0; i < adj.size(); ++i) EXPECT_NEAR(adj[i], want[i], 1e-15);
  }
  const std::vector<double> with_nan = {0.01, NAN, 0.02};
  const std::vector<double> adj = HolmAdjust(with_nan);
  EXPECT_DOUBLE_EQ(adj[0], 0.02);
  EXPECT_TRUE(std::isnan(adj[1]));
  EXPECT_DOUBLE_EQ(adj[2], 0.02);
}

}  // namespace
}  // namespace fbm
