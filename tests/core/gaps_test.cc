#include "fbm/core/gaps.h"

#include <gtest/gtest.h>

namespace fbm {
namespace {

TEST(GapStatistics, HandWorkedRuns) {
  // frames: _ X X _ _ _ X _   (X valid): gaps of 1, 3 and 1 frames
  Trajectories t(1, 8);
  for (int f : {1, 2, 6}) t.SetPosition(0, f, Eigen::Vector3d::Ones());
  const GapStatistics g = ComputeGapStatistics(t, 0);
  EXPECT_EQ(g.num_valid, 3);
  EXPECT_EQ(g.num_gaps, 3);
  EXPECT_EQ(g.longest_gap, 3);
  EXPECT_DOUBLE_EQ(g.mean_gap, 5.0 / 3.0);
  EXPECT_DOUBLE_EQ(g.ValidFraction(8), 3.0 / 8.0);
}

TEST(GapStatistics, NeverSeenMarkerIsOneGap) {
  Trajectories t(1, 4);
  const GapStatistics g = ComputeGapStatistics(t, 0);
  EXPECT_EQ(g.num_valid, 0);
  EXPECT_EQ(g.num_gaps, 1);
  EXPECT_EQ(g.longest_gap, 4);
}

TEST(GapStatistics, FullyValidHasNoGaps) {
  Trajectories t(1, 4);
  for (int f = 0; f < 4; ++f) t.SetPosition(0, f, Eigen::Vector3d::Zero());
  const GapStatistics g = ComputeGapStatistics(t, 0);
  EXPECT_EQ(g.num_gaps, 0);
  EXPECT_EQ(g.mean_gap, 0.0);
}

}  // namespace
}  // namespace fbm
