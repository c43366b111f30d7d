#include "fbm/structure/linkage_clusters.h"

#include <algorithm>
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

// Every merge, its linkage and the clusters left as a scan of every pair of clusters at every
// step finds them, with each pair's linkage recomputed from the matrix (the merge of smallest
// linkage; among equal ones the pair whose smallest markers come first). Dissimilarities are
// multiples of 1/8 below 2, so that sums are exact in any order and linkages tie often; all three
// linkages, unknown pairs, the veto, the known share and cannot-link labels.
struct ScanResult {
  std::vector<std::vector<int>> clusters;
  std::vector<double> heights;
};
ScanResult ScanEveryPair(const LinkageOptions& o, const Eigen::MatrixXd& d, const std::vector<int>& labels) {
  std::vector<std::vector<int>> c;  // by smallest marker, each ascending
  for (int m = 0; m < d.rows(); ++m) c.push_back({m});
  auto label_of = [&](const std::vector<int>& x) {
    for (int m : x) {
      if (!labels.empty() && labels[m] >= 0) return labels[m];
    }
    return -1;
  };
  ScanResult r;
  while (true) {
    double best = std::numeric_limits<double>::infinity();
    int bi = -1, bj = -1;
    for (std::size_t i = 0; i < c.size(); ++i) {
      for (std::size_t j = i + 1; j < c.size(); ++j) {
        const int li = label_of(c[i]), lj = label_of(c[j]);
        if (li >= 0 && lj >= 0 && li != lj) continue;
        double s = 0, lo = std::numeric_limits<double>::infinity(), hi = -lo;
        int n = 0, above = 0;
        for (int a : c[i]) {
          for (int b : c[j]) {
            if (std::isnan(d(a, b))) continue;
            s += d(a, b), ++n, above += d(a, b) > o.threshold;
            lo = std::min(lo, d(a, b)), hi = std::max(hi, d(a, b));
          }
        }
        if (n == 0 || n < o.min_known_fraction * static_cast<double>(c[i].size() * c[j].size())) continue;
        if (above > o.max_share_above * n) continue;
        const double l = o.linkage == Linkage::kAverage ? s / n : o.linkage == Linkage::kSingle ? lo : hi;
        if (l < best) best = l, bi = static_cast<int>(i), bj = static_cast<int>(j);
      }
    }
    if (bi < 0 || !(best <= o.threshold)) break;
    r.heights.push_back(best);
    c[bi].insert(c[bi].end(), c[bj].begin(), c[bj].end());
    std::sort(c[bi].begin(), c[bi].end());
    c.erase(c.begin() + bj);
  }
  r.clusters = c;
  return r;
}

TEST(LinkageClusters, EveryMergeAsAScanOfEveryPair) {
  int merges = 0;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    std::mt19937_64 rng(seed);
    const int M = 5 + static_cast<int>(seed % 40);
    std::uniform_int_distribution<int> eighths(0, 15);
    std::uniform_real_distribution<double> u(0, 1);
    Eigen::MatrixXd d = Eigen::MatrixXd::Zero(M, M);
    const double unknown = seed % 3 == 0 ? 0.2 : 0.0;
    for (int a = 0; a < M; ++a) {
      for (int b = a + 1; b < M; ++b) d(a, b) = d(b, a) = u(rng) < unknown ? NAN : eighths(rng) / 8.0;
    }
    std::vector<int> labels;
    if (seed % 4 == 1) {
      std::uniform_int_distribution<int> label(-1, 2);
      for (int m = 0; m < M; ++m) labels.push_back(label(rng));
    }
    for (Linkage linkage : {Linkage::kAverage, Linkage::kSingle, Linkage::kComplete}) {
      for (double share : {1.0, 0.3}) {
        LinkageOptions o;
        o.linkage = linkage;
        o.threshold = 0.75 + (seed % 5) * 0.125;
        o.max_share_above = share;
        o.min_known_fraction = seed % 2 ? 0.5 : 0.9;
        const LinkageClusters got = ComputeLinkageClusters(o, d, labels);
        const ScanResult want = ScanEveryPair(o, d, labels);
        EXPECT_EQ(got.clusters, want.clusters) << "seed " << seed << " " << LinkageName(linkage) << " share " << share;
        EXPECT_EQ(got.merge_heights, want.heights) << "seed " << seed << " " << LinkageName(linkage) << " share " << share;
        merges += static_cast<int>(want.heights.size());
      }
    }
  }
  EXPECT_GT(merges, 3000);  // the cases merge a lot, not only a little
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
