#include "fbm/structure/relative_rotation.h"

#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

namespace fbm {
namespace {

// Cluster A (4 markers) turns and moves as a whole; cluster B (3 or 2 markers) moves with it and,
// in A's frame, either turns about a fixed point by a known angle (a joint) or translates (skin
// over bone). The angle is then known exactly: a sweep from 0 to 30 deg.
Trajectories Scene(bool joint, int b_markers) {
  const int N = 500;
  Trajectories t(4 + b_markers, N);
  const Eigen::Vector3d a_local[4] = {{0, 0, 0}, {80, 0, 0}, {0, 60, 0}, {0, 0, 70}};
  const Eigen::Vector3d b_local[3] = {{0, 0, -150}, {50, 0, -200}, {0, 40, -230}};
  for (int f = 0; f < N; ++f) {
    const double s = static_cast<double>(f) / (N - 1);
    const Eigen::Isometry3d world_from_a =
        Eigen::Translation3d(100 * s, -50 * s, 900) * Eigen::AngleAxisd(1.2 * s, Eigen::Vector3d(0.3, 0.4, 0.87).normalized());
    for (int k = 0; k < 4; ++k) t.SetPosition(k, f, world_from_a * a_local[k]);
    const Eigen::Isometry3d a_from_b = joint ? Eigen::Isometry3d(Eigen::AngleAxisd(s * 30.0 * M_PI / 180, Eigen::Vector3d::UnitY()))
                                             : Eigen::Isometry3d(Eigen::Translation3d(8 * std::sin(6 * s), 0, 3 * s));
    for (int k = 0; k < b_markers; ++k) t.SetPosition(4 + k, f, world_from_a * (a_from_b * b_local[k]));
  }
  return t;
}

TEST(RelativeRotation, MeasuresAJointsAngleAndIgnoresTranslation) {
  constexpr double kTolDeg = 0.2;  // P99 of a uniform 0-30 deg sweep is 29.7 deg
  for (int b : {3, 2}) {
    const RelativeRotation j = ComputeRelativeRotation(Scene(true, b), {0, 1, 2, 3}, b == 3 ? std::vector<int>{4, 5, 6} : std::vector<int>{4, 5}, 0.0);
    ASSERT_TRUE(j.ok);
    EXPECT_NEAR(j.p99_deg, 29.7, kTolDeg) << b;
    const RelativeRotation s = ComputeRelativeRotation(Scene(false, b), {0, 1, 2, 3}, b == 3 ? std::vector<int>{4, 5, 6} : std::vector<int>{4, 5}, 0.0);
    ASSERT_TRUE(s.ok);
    EXPECT_LT(s.p99_deg, 1e-3) << b;  // float storage only
  }
  // The roles swap when the first cluster is the smaller one.
  const RelativeRotation swapped = ComputeRelativeRotation(Scene(true, 3), {4, 5, 6}, {0, 1, 2, 3}, 0.0);
  ASSERT_TRUE(swapped.ok);
  EXPECT_NEAR(swapped.p99_deg, 29.7, kTolDeg);
}

TEST(RelativeRotation, NeedsThreeMarkersOnOneSide) {
  EXPECT_FALSE(ComputeRelativeRotation(Scene(true, 2), {0, 1}, {4, 5}, 0.5).ok);
}

TEST(RelativeRotation, NoiseSdFromTheClustersSize) {
  const RelativeRotation r = ComputeRelativeRotation(Scene(false, 3), {0, 1, 2, 3}, {4, 5, 6}, 1.0);
  ASSERT_TRUE(r.ok);
  EXPECT_GT(r.noise_sd_deg, 0.5);  // sqrt(2) (1/r_A + 1/r_B) rad with r ~ 40 mm: ~ 3 deg
  EXPECT_LT(r.noise_sd_deg, 10.0);
  // The radii in the order of the arguments, whichever cluster the fit starts from.
  auto rms = [](std::initializer_list<Eigen::Vector3d> p) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& x : p) c += x / static_cast<double>(p.size());
    double s = 0;
    for (const auto& x : p) s += (x - c).squaredNorm() / static_cast<double>(p.size());
    return std::sqrt(s);
  };
  const double ra = rms({{0, 0, 0}, {80, 0, 0}, {0, 60, 0}, {0, 0, 70}});
  const double rb = rms({{0, 0, -150}, {50, 0, -200}, {0, 40, -230}});
  EXPECT_NEAR(r.radius_a_mm, ra, 1e-3);
  EXPECT_NEAR(r.radius_b_mm, rb, 1e-3);
  const RelativeRotation swapped = ComputeRelativeRotation(Scene(false, 3), {4, 5, 6}, {0, 1, 2, 3}, 1.0);
  EXPECT_NEAR(swapped.radius_a_mm, rb, 1e-3);
  EXPECT_NEAR(swapped.radius_b_mm, ra, 1e-3);
}

// A marker fixed in A's frame does not move in it; one turning with B about the joint (the
// origin of A's frame, axis y) by 0-30 deg moves along a chord of 2 r sin(theta / 2), r its
// distance from the axis: at the P99 angle 29.7 deg.
TEST(RelativeDisplacement, ZeroOnTheClusterAndAChordAcrossAJoint) {
  const Trajectories joint = Scene(true, 3);
  const double r = std::hypot(0.0, -150.0);  // marker 4 at (0, 0, -150): distance from the y axis
  EXPECT_NEAR(ComputeRelativeDisplacement(joint, {0, 1, 2, 3}, 4), 2 * r * std::sin(29.7 / 2 * M_PI / 180), 0.3);
  EXPECT_LT(ComputeRelativeDisplacement(joint, {0, 1, 2}, 3), 1e-3);  // marker 3 rides on A
  EXPECT_TRUE(std::isnan(ComputeRelativeDisplacement(joint, {0, 1}, 4)));  // two markers give no frame
}


// Points over a spherical cap about `centre` (2-D spread, as a ball joint moves a marker).
Eigen::Matrix3Xd Cap(const Eigen::Vector3d& centre, double radius, int n, double phase) {
  Eigen::Matrix3Xd p(3, n);
  for (int i = 0; i < n; ++i) {
    const double a = 0.8 * std::sin(0.37 * i + phase), b = 0.6 * std::sin(0.23 * i + 2 * phase);
    p.col(i) = centre + radius * Eigen::Vector3d(std::sin(a) * std::cos(b), std::sin(b), -std::cos(a) * std::cos(b));
  }
  return p;
}

TEST(CommonPivot, RecoversASharedCentreAndRefusesTwoCentres) {
  const Eigen::Vector3d c(10, -20, 30);
  const Eigen::Matrix3Xd a = Cap(c, 150, 200, 0.0), b = Cap(c, 320, 200, 1.0);
  const CommonPivot shared = FitCommonPivot({&a, &b});
  ASSERT_TRUE(shared.ok);
  EXPECT_LT((shared.centre_mm - c).norm(), 1e-6);
  EXPECT_NEAR(shared.radius_mm[0], 150, 1e-6);
  EXPECT_NEAR(shared.radius_mm[1], 320, 1e-6);
  EXPECT_LT(shared.radial_rms_mm, 1e-6);
  // The same second path about a centre 60 mm away: one centre cannot fit both.
  const Eigen::Matrix3Xd far = Cap(c + Eigen::Vector3d(60, 0, 0), 320, 200, 1.0);
  const CommonPivot two = FitCommonPivot({&a, &far});
  ASSERT_TRUE(two.ok);
  EXPECT_GT(two.radial_rms_mm, 5.0);
  // Each alone fits its own sphere exactly.
  EXPECT_LT(FitCommonPivot({&far}).radial_rms_mm, 1e-6);
  // Too few points.
  const Eigen::Matrix3Xd few = a.leftCols(5);
  EXPECT_FALSE(FitCommonPivot({&few, &b}).ok);
}

TEST(CommonPivot, AHingeFitsThoughItsCentreIsOnlyKnownUpToTheAxis) {
  // Circles about the z axis at different heights: every point of the axis is a centre.
  Eigen::Matrix3Xd a(3, 100), b(3, 100);
  for (int i = 0; i < 100; ++i) {
    const double t = 0.02 * i;
    a.col(i) = Eigen::Vector3d(120 * std::cos(t), 120 * std::sin(t), 40);
    b.col(i) = Eigen::Vector3d(90 * std::cos(t + 0.5), 90 * std::sin(t + 0.5), -70);
  }
  const CommonPivot h = FitCommonPivot({&a, &b});
  ASSERT_TRUE(h.ok);
  EXPECT_LT(h.radial_rms_mm, 1e-6);
  EXPECT_LT(std::hypot(h.centre_mm.x(), h.centre_mm.y()), 1e-6);  // on the axis
}

TEST(ClusterFramePaths, AJointsMarkersTurnAboutItsCentreAndTheClustersOwnStayPut) {
  const Trajectories joint = Scene(true, 3);  // B turns about A's origin, axis y (a hinge)
  const ClusterFramePaths p = ComputeClusterFramePaths(joint, {0, 1, 2, 3}, {4, 5, 6, 3});
  ASSERT_TRUE(p.ok);
  ASSERT_EQ(p.paths.size(), 4u);
  const CommonPivot pivot = FitCommonPivot({&p.paths[0], &p.paths[1], &p.paths[2]});
  ASSERT_TRUE(pivot.ok);
  EXPECT_LT(pivot.radial_rms_mm, 1e-3);
  // On the y axis through A's origin, which the reference frame (frame 0) puts at (0, 0, 900).
  EXPECT_LT(std::hypot(pivot.centre_mm.x(), pivot.centre_mm.z() - 900), 1e-2);
  EXPECT_LT(PathExtent(p.paths[3]), 1e-3);                // marker 3 rides on A
  EXPECT_NEAR(PathExtent(p.paths[0]), 150 * 15.0 * M_PI / 180, 10.0);  // an arc of 30 deg at 150 mm: half of it from the mean
  EXPECT_FALSE(ComputeClusterFramePaths(joint, {0, 1}, {4}).ok);
}

}  // namespace
}  // namespace fbm
