#include "fbm/stats/partition_metrics.h"

#include <cmath>

#include <gtest/gtest.h>

namespace fbm {
namespace {

TEST(PartitionMetrics, IdenticalUpToRelabelling) {
  const auto r = ComparePartitions({0, 0, 1, 1, 2}, {5, 5, 3, 3, 9});
  EXPECT_DOUBLE_EQ(r.adjusted_rand_index, 1.0);
  EXPECT_NEAR(r.normalized_mutual_information, 1.0, 1e-12);
  EXPECT_NEAR(r.variation_of_information, 0.0, 1e-12);
}

TEST(PartitionMetrics, HandWorkedValues) {
  // ARI of {0,0,1,1} vs {0,0,1,2}: index 1, expected 2 x 1 / 6, max 1.5 -> 4/7.
  EXPECT_NEAR(ComparePartitions({0, 0, 1, 1}, {0, 0, 1, 2}).adjusted_rand_index, 4.0 / 7.0, 1e-12);
  // {0,0,0,1,1,1} vs {0,0,1,1,2,2}: H(U) = ln 2, H(V) = ln 3, I = (2/3) ln 2.
  const auto r = ComparePartitions({0, 0, 0, 1, 1, 1}, {0, 0, 1, 1, 2, 2});
  const double i = 2.0 / 3.0 * std::log(2.0);
  EXPECT_NEAR(r.normalized_mutual_information, i / (0.5 * (std::log(2.0) + std::log(3.0))), 1e-12);
  EXPECT_NEAR(r.variation_of_information, std::log(2.0) + std::log(3.0) - 2 * i, 1e-12);
  EXPECT_NEAR(r.adjusted_rand_index, 0.24242424242424243, 1e-12);  // scikit-learn's documented value
}

TEST(PartitionMetrics, DegenerateCases) {
  EXPECT_EQ(ComparePartitions({}, {}).adjusted_rand_index, 1.0);
  EXPECT_EQ(ComparePartitions({0, 0, 0}, {1, 1, 1}).adjusted_rand_index, 1.0);
  EXPECT_EQ(ComparePartitions({0, 1, 2}, {0, 1, 2}).adjusted_rand_index, 1.0);
  EXPECT_LT(ComparePartitions({0, 0, 0, 0}, {0, 1, 2, 3}).adjusted_rand_index, 1e-12);
}

}  // namespace
}  // namespace fbm
