#include "fbm/core/trajectories.h"

#include <cmath>

#include <gtest/gtest.h>

namespace fbm {
namespace {

TEST(Trajectories, StartsAllMissing) {
  Trajectories t(3, 5);
  EXPECT_EQ(t.NumMarkers(), 3);
  EXPECT_EQ(t.NumFrames(), 5);
  EXPECT_EQ(t.NumValidSamples(), 0);
  for (int f = 0; f < 5; ++f) {
    EXPECT_FALSE(t.IsValid(1, f));
    EXPECT_TRUE(std::isnan(t.MarkerData(1)[3 * f]));  // a gap is never stored as data
  }
}

TEST(Trajectories, SetAndGetAreMarkerMajor) {
  Trajectories t(2, 3);
  t.SetPosition(1, 2, {1.0, 2.0, 3.0});
  EXPECT_TRUE(t.IsValid(1, 2));
  EXPECT_EQ(t.Position(1, 2), Eigen::Vector3d(1.0, 2.0, 3.0));
  EXPECT_EQ(t.MarkerData(1)[6], 1.0);
  EXPECT_EQ(t.MarkerValidity(1)[2], 1);
  EXPECT_EQ(t.NumValid(1), 1);
  EXPECT_EQ(t.NumValid(0), 0);
  t.SetMissing(1, 2);
  EXPECT_FALSE(t.IsValid(1, 2));
  EXPECT_TRUE(std::isnan(t.MarkerData(1)[6]));
}

TEST(Trajectories, ZeroIsAValidPositionWhenSet) {
  Trajectories t(1, 1);
  t.SetPosition(0, 0, Eigen::Vector3d::Zero());
  EXPECT_TRUE(t.IsValid(0, 0));
}

TEST(TrajectoriesDeathTest, ReadingAGapAborts) {
  Trajectories t(1, 2);
  EXPECT_DEATH(t.Position(0, 0), "IsValid");
}

TEST(TrajectoriesDeathTest, StoringNanAborts) {
  Trajectories t(1, 2);
  EXPECT_DEATH(t.SetPosition(0, 0, Eigen::Vector3d(NAN, 0, 0)), "Storable");
  EXPECT_DEATH(t.SetPosition(0, 0, Eigen::Vector3d(0, 1e39, 0)), "Storable");
}

TEST(Trajectories, StorableMeansFiniteAndWithinFloatRange) {
  EXPECT_TRUE(Trajectories::Storable(Eigen::Vector3d(1, -2e38, 3)));
  EXPECT_FALSE(Trajectories::Storable(Eigen::Vector3d(1, -4e38, 3)));
  EXPECT_FALSE(Trajectories::Storable(Eigen::Vector3d(INFINITY, 0, 0)));
  EXPECT_FALSE(Trajectories::Storable(Eigen::Vector3d(0, 0, NAN)));
}

TEST(Trajectories, SelectMarkersReorders) {
  Trajectories t(3, 2);
  for (int m = 0; m < 3; ++m) t.SetPosition(m, 1, Eigen::Vector3d::Constant(m));
  const Trajectories s = t.SelectMarkers({2, 0});
  ASSERT_EQ(s.NumMarkers(), 2);
  EXPECT_EQ(s.Position(0, 1).x(), 2.0);
  EXPECT_EQ(s.Position(1, 1).x(), 0.0);
  EXPECT_FALSE(s.IsValid(0, 0));
}

TEST(Trajectories, EmptyIsAllowed) {
  Trajectories t(0, 0);
  EXPECT_EQ(t.NumValidSamples(), 0);
}

}  // namespace
}  // namespace fbm
