#include "fbm/structure/linkage_clusters.h"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

namespace fbm {
namespace {

// Brute-force average linkage: recompute every cluster pair's mean from the matrix at each step.
// With `max_share_above` < 1 a pair of clusters is skipped when more than that share of its known
// pairs is above the threshold.
std::vector<std::vector<int>> BruteForceAverage(const Eigen::MatrixXd& d, double threshold, double max_share_above = 1.0) {
  std::vector<std::vector<int>> c;
  for (int m = 0; m < d.rows(); ++m) c.push_back({m});
  while (true) {
    double best = std::numeric_limits<double>::infinity();
    int bi = -1, bj = -1;
    for (std::size_t i = 0; i < c.size(); ++i) {
      for (std::size_t j = i + 1; j < c.size(); ++j) {
        double s = 0;
        int n = 0, above = 0;
        for (int a : c[i]) {
          for (int b : c[j]) {
            if (!std::isnan(d(a, b))) s += d(a, b), ++n, above += d(a, b) > threshold;
          }
        }
        if (n == 0 || n < 0.5 * static_cast<double>(c[i].size() * c[j].size())) continue;
        if (above > max_share_above * n) continue;
        if (s / n < best) best = s / n, bi = static_cast<int>(i), bj = static_cast<int>(j);
      }
    }
    if (bi < 0 || best > threshold) break;
    c[bi].insert(c[bi].end(), c[bj].begin(), c[bj].end());
    c.erase(c.begin() + bj);
  }
  for (auto& x : c) std::sort(x.begin(), x.end());
  std::sort(c.begin(), c.end());
  return c;
}

Eigen::MatrixXd RandomDissimilarity(int M, std::uint64_t seed, double unknown_fraction) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(M, M);
  for (int a = 0; a < M; ++a) {
    for (int b = a + 1; b < M; ++b) d(a, b) = d(b, a) = u(rng) < unknown_fraction ? NAN : u(rng);
  }
  return d;
}

TEST(LinkageClusters, AverageLinkageMatchesBruteForce) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const Eigen::MatrixXd d = RandomDissimilarity(14, seed, seed % 2 ? 0.0 : 0.15);
    for (double threshold : {0.2, 0.45, 0.6}) {
      LinkageOptions o;
      o.threshold = threshold;
      auto got = ComputeLinkageClusters(o, d).clusters;
      std::sort(got.begin(), got.end());
      EXPECT_EQ(got, BruteForceAverage(d, threshold)) << "seed " << seed << " threshold " << threshold;
    }
  }
}

TEST(LinkageClusters, VetoMatchesBruteForce) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const Eigen::MatrixXd d = RandomDissimilarity(14, seed, seed % 2 ? 0.0 : 0.15);
    for (double share : {0.0, 0.25, 0.5}) {
      LinkageOptions o;
      o.threshold = 0.5;
      o.max_share_above = share;
      auto got = ComputeLinkageClusters(o, d).clusters;
      std::sort(got.begin(), got.end());
      EXPECT_EQ(got, BruteForceAverage(d, 0.5, share)) << "seed " << seed << " share " << share;
    }
  }
}

// A marker near a joint (2) is rigid with both sides; 3 is rigid with 2 but not with 0: average
// linkage takes 3 into {0, 1, 2} on the mean, the veto (no pair above the cut) keeps it out.
TEST(LinkageClusters, VetoKeepsAMarkerOutThatOnePairRejects) {
  Eigen::MatrixXd d = Eigen::MatrixXd::Constant(4, 4, 0.2);
  auto set = [&](int a, int b, double v) { d(a, b) = d(b, a) = v; };
  set(0, 3, 1.4);
  set(1, 3, 0.7);
  LinkageOptions o;
  o.threshold = 1.0;
  EXPECT_EQ(ComputeLinkageClusters(o, d).clusters.size(), 1u);
  o.max_share_above = 0.0;
  const auto r = ComputeLinkageClusters(o, d).clusters;
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0], (std::vector<int>{0, 1, 2}));
  o.max_share_above = 1.5;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
}

// Two tight blocks far apart: every linkage finds them; a threshold below the block spread
// leaves singletons.
TEST(LinkageClusters, TwoBlocks) {
  Eigen::MatrixXd d = Eigen::MatrixXd::Constant(6, 6, 10.0);
  for (int a = 0; a < 6; ++a) {
    for (int b = 0; b < 6; ++b) {
      if ((a < 3) == (b < 3)) d(a, b) = 1.0;
    }
  }
  for (Linkage l : {Linkage::kAverage, Linkage::kSingle, Linkage::kComplete}) {
    LinkageOptions o;
    o.linkage = l;
    o.threshold = 2.0;
    const auto r = ComputeLinkageClusters(o, d);
    ASSERT_EQ(r.clusters.size(), 2u) << LinkageName(l);
    EXPECT_EQ(r.clusters[0], (std::vector<int>{0, 1, 2}));
    EXPECT_EQ(r.merge_heights.size(), 4u);
    o.threshold = 0.5;
    EXPECT_EQ(ComputeLinkageClusters(o, d).clusters.size(), 6u);
  }
}

// Unknown pairs are no evidence: markers that share no known pair never merge.
TEST(LinkageClusters, UnknownPairsNeverMerge) {
  Eigen::MatrixXd d = Eigen::MatrixXd::Constant(3, 3, NAN);
  d(0, 1) = d(1, 0) = 0.1;
  LinkageOptions o;
  o.threshold = 1.0;
  const auto r = ComputeLinkageClusters(o, d);
  EXPECT_EQ(r.clusters.size(), 2u);
}

// A marker merged with the wrong cluster moves to the one it fits on average.
TEST(RefineClusters, MovesAMarkerToItsBestCluster) {
  Eigen::MatrixXd d = Eigen::MatrixXd::Constant(5, 5, 5.0);
  auto set = [&](int a, int b, double v) { d(a, b) = d(b, a) = v; };
  set(0, 1, 0.1);
  set(2, 3, 0.1);
  set(4, 2, 0.2);
  set(4, 3, 0.2);
  set(4, 0, 0.8);
  set(4, 1, 0.9);
  std::vector<std::vector<int>> c = {{0, 1, 4}, {2, 3}};
  EXPECT_EQ(RefineClusters(d, 1.0, 10, &c), 1);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0], (std::vector<int>{0, 1}));
  EXPECT_EQ(c[1], (std::vector<int>{2, 3, 4}));
}

TEST(LinkageClusters, ParsesNamesAndRejectsBadOptions) {
  Linkage l;
  EXPECT_TRUE(ParseLinkage("single", &l));
  EXPECT_EQ(l, Linkage::kSingle);
  EXPECT_FALSE(ParseLinkage("ward", &l));
  LinkageOptions o;
  o.min_known_fraction = 0;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
}

}  // namespace
}  // namespace fbm
