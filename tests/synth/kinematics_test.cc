#include "fbm/synth/kinematics.h"

#include <numbers>

#include <gtest/gtest.h>

namespace fbm::synth {
namespace {

constexpr double kTolerance = 1e-9;
constexpr double kHalfPi = std::numbers::pi / 2;

// Root at (0, 0, 1000); a child 300 mm below on a hinge about y; a marker 100 mm below the
// child's origin.
Body TwoSegments() {
  Body b = BuiltinBody("chain", 2, 1);
  b.segments[0].joint_in_parent_mm = {0, 0, 1000};
  b.segments[1].joint.type = JointType::kHinge;
  b.segments[1].joint.axis = Eigen::Vector3d::UnitY();
  b.segments[1].joint.limits_deg[0] = {0, 120};
  b.markers = {{"m", 1, {0, 0, -100}}};
  return b;
}

TEST(Kinematics, HingeByHand) {
  const Body b = TwoSegments();
  Pose p = Pose::Rest(b);
  p.angles_rad[1][0] = kHalfPi;  // Ry(90 deg) takes (0, 0, -100) to (-100, 0, 0)
  const auto w = ForwardKinematics(b, p);
  EXPECT_LT((w[1].translation() - Eigen::Vector3d(0, 0, 700)).norm(), kTolerance);
  EXPECT_LT((MarkerPositions(b, w)[0] - Eigen::Vector3d(-100, 0, 700)).norm(), kTolerance);
}

TEST(Kinematics, RootRotationAndTranslation) {
  const Body b = TwoSegments();
  Pose p = Pose::Rest(b);
  p.angles_rad[1][0] = kHalfPi;
  p.root_rotation = Eigen::AngleAxisd(kHalfPi, Eigen::Vector3d::UnitZ());
  p.root_translation_mm = {10, 20, 30};
  // Rz(90) takes the marker's (-100, 0, -300) from the root to (0, -100, -300).
  const auto w = ForwardKinematics(b, p);
  EXPECT_LT((MarkerPositions(b, w)[0] - Eigen::Vector3d(10, -80, 730)).norm(), kTolerance);
}

TEST(Kinematics, BallJointIsZyxAndItsAngle) {
  Joint j;
  j.type = JointType::kBall;
  const Eigen::Matrix3d r = JointRotation(j, {kHalfPi, 0, kHalfPi});
  // x first: Rx(90) (0,1,0) = (0,0,1); then z: Rz(90) (0,0,1) = (0,0,1). And (1,0,0) -> (0,1,0).
  EXPECT_LT((r * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitZ()).norm(), kTolerance);
  EXPECT_LT((r * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), kTolerance);
  EXPECT_NEAR(JointAngleFromRest(j, {0.3, 0, 0}), 0.3, kTolerance);
  Joint fixed;
  fixed.type = JointType::kFixed;
  EXPECT_EQ(JointRotation(fixed, {1, 2, 3}), Eigen::Matrix3d::Identity());
}

}  // namespace
}  // namespace fbm::synth
