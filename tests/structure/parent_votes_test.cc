#include "fbm/structure/parent_votes.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace fbm {
namespace {

void Set(Eigen::MatrixXd& m, int a, int b, double v) { m(a, b) = m(b, a) = v; }

TEST(ParentVotes, HandMadeChainOfThreeGroups) {
  // Groups {0,1} (root), {2,3}, {4,5}; near pairs across joints: 1-2 and 3-4.
  Eigen::MatrixXd re = Eigen::MatrixXd::Constant(6, 6, 100);
  Set(re, 1, 2, 10);
  Set(re, 0, 3, 12);
  Set(re, 3, 4, 10);
  Set(re, 2, 5, 11);
  const ParentVotesResult r = ComputeParentVotes({{0, 1}, {2, 3}, {4, 5}}, re, 0);
  EXPECT_EQ(r.parent, (std::vector<int>{-1, 0, 1}));
  EXPECT_EQ(r.votes[2].at(1), 2);
  // Group 1's markers: 2 -> 1 (10), 3 -> 4 is in its subtree, so 3 -> 0 (12).
  EXPECT_EQ(r.votes[1].at(0), 2);
  EXPECT_EQ(r.votes[1].count(2), 0u);
}

TEST(ParentVotes, TieGoesToTheSmallestDistanceRange) {
  // Group 2 = {4, 5}: 4 votes for group 0 (R^E 9), 5 for group 1 (R^E 8): group 1 wins.
  Eigen::MatrixXd re = Eigen::MatrixXd::Constant(6, 6, 100);
  Set(re, 4, 0, 9);
  Set(re, 5, 2, 8);
  const ParentVotesResult r = ComputeParentVotes({{0, 1}, {2, 3}, {4, 5}}, re, 0);
  EXPECT_EQ(r.parent[2], 1);
  EXPECT_EQ(r.votes[2].at(0), 1);
  EXPECT_EQ(r.votes[2].at(1), 1);
}

TEST(ParentVotes, UnknownEverywhereFallsBackToTheRoot) {
  Eigen::MatrixXd re = Eigen::MatrixXd::Constant(3, 3, NAN);
  re.diagonal().setZero();
  const ParentVotesResult r = ComputeParentVotes({{0}, {1}, {2}}, re, 1);
  EXPECT_EQ(r.parent, (std::vector<int>{1, -1, 1}));
  EXPECT_EQ(r.notes.size(), 2u);
}

TEST(ParentVotes, AlwaysATreeOnRandomInputs) {
  std::mt19937_64 rng(99);
  for (int trial = 0; trial < 500; ++trial) {
    const int M = std::uniform_int_distribution<int>(1, 25)(rng);
    const int G = std::uniform_int_distribution<int>(1, M)(rng);
    std::vector<std::vector<int>> groups(G);
    for (int m = 0; m < M; ++m) groups[m < G ? m : std::uniform_int_distribution<int>(0, G - 1)(rng)].push_back(m);
    Eigen::MatrixXd re(M, M);
    std::uniform_real_distribution<double> u(0, 100);
    std::bernoulli_distribution unknown(0.2);
    for (int a = 0; a < M; ++a) {
      re(a, a) = 0;
      for (int b = a + 1; b < M; ++b) Set(re, a, b, unknown(rng) ? NAN : std::round(u(rng)));  // ties too
    }
    const int root = std::uniform_int_distribution<int>(0, G - 1)(rng);
    const ParentVotesResult r = ComputeParentVotes(groups, re, root);
    ASSERT_EQ(r.parent[root], -1);
    for (int g = 0; g < G; ++g) {
      if (g == root) continue;
      ASSERT_GE(r.parent[g], 0);
      int steps = 0, x = g;
      while (x != root) {
        x = r.parent[x];
        ASSERT_GE(x, 0);
        ASSERT_LE(++steps, G) << "cycle in trial " << trial;
      }
    }
  }
}

}  // namespace
}  // namespace fbm
