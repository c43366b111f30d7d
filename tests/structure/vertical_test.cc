#include "fbm/structure/vertical.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "fbm/structure/pipeline.h"
#include "fbm/io/capture_io.h"
#include "fbm/synth/synthesize.h"
#include "tests/support/test_data.h"

namespace fbm {
namespace {

TEST(Vertical, FileConvention) {
  Capture c;
  c.source.format = "trc";
  EXPECT_EQ(ConventionalVertical(c), Eigen::Vector3d::UnitY());
  c.source.format = "c3d";
  EXPECT_EQ(ConventionalVertical(c), Eigen::Vector3d::UnitZ());
  EXPECT_FALSE(StatedScreenVertical(c).has_value());
  c.c3d_parameters.Group("POINT").Set(Parameter::Strings("Y_SCREEN", {"-X"}));
  EXPECT_EQ(*StatedScreenVertical(c), -Eigen::Vector3d::UnitX());
  c.c3d_parameters.Group("POINT").Set(Parameter::Strings("Y_SCREEN", {"Z"}));
  EXPECT_FALSE(StatedScreenVertical(c).has_value());
  EXPECT_FALSE(StatedScreenAxis(c, "X_SCREEN").has_value());
  c.c3d_parameters.Group("POINT").Set(Parameter::Strings("X_SCREEN", {"+y"}));
  EXPECT_EQ(*StatedScreenAxis(c, "X_SCREEN"), Eigen::Vector3d::UnitY());
}

// A body standing on a floor (a generated chain standing on its lowest segment, with the lowest
// marker of every frame on z = 0 and the rest moving above it): the floor rule finds +z in any
// orientation of the capture, within a degree.
TEST(Vertical, FindsTheFloorInAnyOrientation) {
  constexpr double kMaxErrorDeg = 1.0;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n;
  Trajectories t(6, 400);
  for (int f = 0; f < 400; ++f) {
    const double a = 0.01 * f;
    t.SetPosition(0, f, Eigen::Vector3d(100 * std::cos(a), 100 * std::sin(a), n(rng) * 0.3));      // a foot on the floor
    t.SetPosition(1, f, Eigen::Vector3d(100 * std::cos(a) + 200, 100 * std::sin(a), 0.3 * n(rng)));  // the other foot
    for (int m = 2; m < 6; ++m) {
      t.SetPosition(m, f, Eigen::Vector3d(150 * std::cos(a + m) + 30 * std::sin(0.05 * f * m), 150 * std::sin(a + m),
                                          400.0 * m + 80 * std::sin(0.03 * f * m)));
    }
  }
  for (int trial = 0; trial < 4; ++trial) {
    const Eigen::Matrix3d R = trial == 0 ? Eigen::Matrix3d::Identity()
                                         : Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
    const VerticalEstimate v = EstimateVertical(t.RigidlyMoved(R, Eigen::Vector3d(100, -2000, 500)));
    // The lattice's spreads are shared out over threads: the same estimate on one.
    const VerticalEstimate one = EstimateVertical(t.RigidlyMoved(R, Eigen::Vector3d(100, -2000, 500)), 1);
    EXPECT_EQ(one.up, v.up) << trial;
    EXPECT_EQ(one.floor_spread_mm, v.floor_spread_mm) << trial;
    EXPECT_EQ(one.ratio_other, v.ratio_other) << trial;
    const double error = std::acos(std::clamp(v.up.dot(R * Eigen::Vector3d::UnitZ()), -1.0, 1.0)) * 180 / M_PI;
    EXPECT_LT(error, kMaxErrorDeg) << trial;
    EXPECT_TRUE(v.confident) << trial;
  }
}

// Real recordings with a known vertical: walking and dancing (Qualisys TSV, z-up) and an OpenSim
// TRC (y-up).
TEST(Vertical, FindsTheVerticalOfRealRecordings) {
  constexpr double kMaxErrorDeg = 15.0;
  const std::vector<std::pair<std::string, Eigen::Vector3d>> files = {
      {"mocaptoolbox/walk2.tsv", Eigen::Vector3d::UnitZ()},
      {"mocaptoolbox/dance1.tsv", Eigen::Vector3d::UnitZ()},
      {"btkdata/MOTEK_T.trc", Eigen::Vector3d::UnitY()}};
  for (const auto& [file, up] : files) {
    const std::string path = testing::RealFile(file);
    FBM_REQUIRE_REAL_FILE(path);
    const VerticalEstimate v = EstimateVertical(ReadCapture(path).points);
    EXPECT_LT(std::acos(std::clamp(v.up.dot(up), -1.0, 1.0)) * 180 / M_PI, kMaxErrorDeg) << file;
  }
}

}  // namespace
}  // namespace fbm
