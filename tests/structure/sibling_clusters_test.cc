#include "fbm/structure/sibling_clusters.h"

#include <cmath>

#include <gtest/gtest.h>

namespace fbm {
namespace {

TEST(SiblingClusters, JoinsOnlyWhenBothCriteriaPassAgainstTheInitialMarker) {
  // 0-1 pass both; 0-2 fails coherence; 1-2 would pass but 1 is no initial (no linkage);
  // 2-3 pass; 0-3 unknown.
  Eigen::MatrixXd re = Eigen::MatrixXd::Constant(4, 4, 100), rc = Eigen::MatrixXd::Constant(4, 4, 100);
  auto set = [](Eigen::MatrixXd& m, int a, int b, double v) { m(a, b) = m(b, a) = v; };
  set(re, 0, 1, 1);
  set(rc, 0, 1, 1);
  set(re, 0, 2, 1);
  set(rc, 0, 2, 50);
  set(re, 1, 2, 1);
  set(rc, 1, 2, 1);
  set(re, 2, 3, 5);
  set(rc, 2, 3, 5);
  set(re, 0, 3, NAN);
  set(rc, 0, 3, NAN);
  const auto g = ComputeSiblingClusters({0, 1, 2, 3}, re, rc, 5, 5);
  ASSERT_EQ(g.size(), 2u);
  EXPECT_EQ(g[0], (std::vector<int>{0, 1}));
  EXPECT_EQ(g[1], (std::vector<int>{2, 3}));  // at the threshold counts as below
}

TEST(SiblingClusters, TdcbOrderDecidesTheInitialMarker) {
  Eigen::MatrixXd re = Eigen::MatrixXd::Zero(3, 3), rc = Eigen::MatrixXd::Zero(3, 3);
  re(0, 2) = re(2, 0) = 10;  // 0 and 2 apart, both close to 1
  const auto a = ComputeSiblingClusters({0, 1, 2}, re, rc, 1, 1);
  EXPECT_EQ(a.size(), 2u);
  const auto b = ComputeSiblingClusters({1, 0, 2}, re, rc, 1, 1);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].front(), 1);
}

TEST(SiblingClusters, NanThresholdAdmitsNobody) {
  const auto g = ComputeSiblingClusters({0, 1}, Eigen::MatrixXd::Zero(2, 2), Eigen::MatrixXd::Zero(2, 2), NAN, 1);
  EXPECT_EQ(g.size(), 2u);
}

}  // namespace
}  // namespace fbm
