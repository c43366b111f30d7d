#include "fbm/structure/joint_residual.h"

#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

namespace fbm {
namespace {

// A chain of three parts: A (4 markers) moves freely; B (3 markers) turns about the joint J_AB,
// fixed in A, through two angles at once (a ball joint); C (2 markers) turns about J_BC, fixed in
// B, 120 mm from J_AB. In A's frame B's markers keep their distances to J_AB exactly; C's keep
// theirs to no point, because J_BC itself swings on a sphere of 120 mm about J_AB while C turns.
Trajectories Chain() {
  const int N = 600;
  Trajectories t(9, N);
  const Eigen::Vector3d a_local[4] = {{0, 0, 0}, {80, 0, 0}, {0, 60, 0}, {0, 0, 70}};
  const Eigen::Vector3d j_ab(10, 20, -120), j_bc(0, 0, -120);  // j_bc in B's frame, about j_ab
  const Eigen::Vector3d b_local[3] = {{30, 0, -40}, {-20, 25, -70}, {0, -30, -100}};
  const Eigen::Vector3d c_local[2] = {{25, 0, -60}, {-10, 20, -150}};
  for (int f = 0; f < N; ++f) {
    const double s = static_cast<double>(f) / (N - 1);
    const Eigen::Isometry3d world_from_a =
        Eigen::Translation3d(100 * s, -50 * s, 900) * Eigen::AngleAxisd(0.8 * s, Eigen::Vector3d(0.3, 0.4, 0.87).normalized());
    for (int k = 0; k < 4; ++k) t.SetPosition(k, f, world_from_a * a_local[k]);
    const Eigen::Isometry3d a_from_b = Eigen::Translation3d(j_ab) * Eigen::AngleAxisd(0.6 * std::sin(7 * s), Eigen::Vector3d::UnitX()) *
                                       Eigen::AngleAxisd(0.5 * std::sin(11 * s + 1), Eigen::Vector3d::UnitY());
    for (int k = 0; k < 3; ++k) t.SetPosition(4 + k, f, world_from_a * a_from_b * b_local[k]);
    const Eigen::Isometry3d b_from_c = Eigen::Translation3d(j_bc) * Eigen::AngleAxisd(0.7 * std::sin(5 * s + 2), Eigen::Vector3d::UnitY());
    for (int k = 0; k < 2; ++k) t.SetPosition(7 + k, f, world_from_a * a_from_b * b_from_c * c_local[k]);
  }
  return t;
}

TEST(JointResidual, NearZeroAcrossOneJointAndLargeAcrossTwo) {
  const Trajectories t = Chain();
  const double ab = ComputeJointResidual(t, {0, 1, 2, 3}, {4, 5, 6});
  const double ba = ComputeJointResidual(t, {4, 5, 6}, {0, 1, 2, 3});  // B posed, A's markers about J_AB in B
  const double bc = ComputeJointResidual(t, {4, 5, 6}, {7, 8});
  const double cb = ComputeJointResidual(t, {7, 8}, {4, 5, 6});  // C has no frame: B is posed
  const double ac = ComputeJointResidual(t, {0, 1, 2, 3}, {7, 8});
  EXPECT_LT(ab, 1e-3);  // float storage only
  EXPECT_LT(ba, 1e-3);
  EXPECT_LT(bc, 1e-3);
  EXPECT_EQ(bc, cb);  // the same fit: B posed either way
  // J_BC swings on a 120 mm sphere about J_AB while C turns about it: millimetres (5.9 here)
  EXPECT_GT(ac, 3.0);
}

TEST(JointResidual, NeedsAFrameOnOneSide) {
  const Trajectories t = Chain();
  EXPECT_TRUE(std::isnan(ComputeJointResidual(t, {7, 8}, {0, 1})));
  EXPECT_TRUE(std::isnan(ComputeJointResidual(t, {0, 1, 2}, {})));
}

}  // namespace
}  // namespace fbm
