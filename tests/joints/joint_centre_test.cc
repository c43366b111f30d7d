#include "fbm/joints/joint_centre.h"

#include <cmath>
#include <random>

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include "fbm/joints/cost_functions/joint_gap_cost.h"
#include "fbm/joints/cost_functions/sphere_cost.h"
#include "fbm/stats/rigid_fit.h"
#include "fbm/synth/rigid_chain.h"
#include "tests/support/test_data.h"

namespace fbm {
namespace {

constexpr double kExactMm = 1e-6;    // noise-free double poses: the bound
constexpr double kFloatMm = 2e-3;    // poses from float trajectories (0.1 um steps at 2 m)
constexpr double kGradientPrecision = 1e-8;  // numeric vs automatic derivatives, relative

Eigen::Isometry3d RandomIsometry(std::mt19937_64& rng, double angle_rad, double shift_mm) {
  std::normal_distribution<double> g;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(angle_rad, Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized()).toRotationMatrix();
  t.translation() = shift_mm * Eigen::Vector3d(g(rng), g(rng), g(rng));
  return t;
}

// Exact poses of a joint between two moving segments. `axis` set: a hinge about it (parent frame).
struct JointPoses {
  SegmentPoses parent, child;
  Eigen::Vector3d c_parent{40.0, -20.0, -150.0}, c_child{-10.0, 30.0, 200.0};
};

JointPoses MakeJoint(int frames, double amplitude_deg, std::uint64_t seed, const Eigen::Vector3d* axis = nullptr,
                     double translation_noise_mm = 0.0) {
  JointPoses j;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (SegmentPoses* p : {&j.parent, &j.child}) {
    p->world_from_segment.resize(static_cast<std::size_t>(frames));
    p->valid.assign(static_cast<std::size_t>(frames), 1);
    p->rms_mm.assign(static_cast<std::size_t>(frames), 0.0);
  }
  const double a = amplitude_deg * M_PI / 180.0;
  for (int f = 0; f < frames; ++f) {
    const Eigen::Isometry3d world_from_parent = RandomIsometry(rng, 0.5 * u(rng), 300.0);
    Eigen::Matrix3d r;
    if (axis != nullptr) {
      r = Eigen::AngleAxisd(a * u(rng), *axis).toRotationMatrix();
    } else {
      r = (Eigen::AngleAxisd(a * u(rng), Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(a * u(rng), Eigen::Vector3d::UnitY()) *
           Eigen::AngleAxisd(a * u(rng), Eigen::Vector3d::UnitZ())).toRotationMatrix();
    }
    Eigen::Isometry3d parent_from_child = Eigen::Isometry3d::Identity();
    parent_from_child.linear() = r;
    parent_from_child.translation() = j.c_parent - r * j.c_child;
    j.parent.world_from_segment[static_cast<std::size_t>(f)] = world_from_parent;
    j.child.world_from_segment[static_cast<std::size_t>(f)] = world_from_parent * parent_from_child;
    j.child.world_from_segment[static_cast<std::size_t>(f)].translation() +=
        translation_noise_mm * Eigen::Vector3d(g(rng), g(rng), g(rng));
  }
  return j;
}

TEST(JointGapCost, GradientChecker) {
  std::mt19937_64 rng(1);
  const ceres::NumericDiffOptions numeric;
  for (int trial = 0; trial < 10; ++trial) {
    std::unique_ptr<ceres::CostFunction> cost(
        internal::JointGapCost::Create(RandomIsometry(rng, 2.0, 300.0), RandomIsometry(rng, 2.0, 300.0)));
    const ceres::GradientChecker checker(cost.get(), static_cast<const std::vector<const ceres::Manifold*>*>(nullptr),
                                         numeric);
    double cp[3] = {10.0 * trial, -20.0, 35.0}, cc[3] = {-5.0, 7.0 * trial, 120.0};
    const double* params[] = {cp, cc};
    ceres::GradientChecker::ProbeResults results;
    EXPECT_TRUE(checker.Probe(params, kGradientPrecision, &results)) << results.error_log;
  }
}

TEST(SphereCost, GradientChecker) {
  std::mt19937_64 rng(2);
  std::normal_distribution<double> g;
  const ceres::NumericDiffOptions numeric;
  for (int trial = 0; trial < 10; ++trial) {
    std::unique_ptr<ceres::CostFunction> cost(
        internal::SphereCost::Create(Eigen::Vector3d(100.0 * g(rng), 100.0 * g(rng), 100.0 * g(rng))));
    const ceres::GradientChecker checker(cost.get(), static_cast<const std::vector<const ceres::Manifold*>*>(nullptr),
                                         numeric);
    double centre[3] = {g(rng), 5.0 * g(rng), -3.0}, radius[1] = {80.0};
    const double* params[] = {centre, radius};
    ceres::GradientChecker::ProbeResults results;
    EXPECT_TRUE(checker.Probe(params, kGradientPrecision, &results)) << results.error_log;
  }
}

TEST(JointCentreScore, NoiseFreeRecoversTheCentre) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const JointPoses j = MakeJoint(200, 30.0, seed);
    const JointCentre r = FitJointCentreScore(JointCentreOptions{}, j.parent, j.child);
    ASSERT_TRUE(r.IsUsable()) << r.message;
    EXPECT_LT((r.centre_in_parent - j.c_parent).norm(), kExactMm);
    EXPECT_LT((r.centre_in_child - j.c_child).norm(), kExactMm);
    EXPECT_LT(r.rms_gap_mm, kExactMm);
    EXPECT_GT(r.conditioning, 0.1);
    EXPECT_GT(r.rom_deg, 25.0);
    EXPECT_EQ(r.frames_used, 200);
    for (int f = 0; f < 200; f += 50) {
      EXPECT_TRUE(r.world_valid[static_cast<std::size_t>(f)]);
      EXPECT_LT((r.world_mm[static_cast<std::size_t>(f)] - j.parent.world_from_segment[static_cast<std::size_t>(f)] * j.c_parent).norm(),
                kExactMm);
    }
  }
}

TEST(JointCentreScore, RecoversTheJointsOfAGeneratedChain) {
  synth::RigidChainTruth truth;
  const Capture c = synth::GenerateRigidChain({.num_segments = 4, .markers_per_segment = 3, .seconds = 10.0}, &truth);
  std::vector<SegmentPoses> poses;
  for (int s = 0; s < 4; ++s) {
    poses.push_back(ComputeSegmentPoses(SegmentPosesOptions{}, c.points, testing::IndicesOf(truth.marker_segment, s), 0));
  }
  for (int s = 1; s < 4; ++s) {
    const JointCentre r = FitJointCentreScore(JointCentreOptions{}, poses[static_cast<std::size_t>(s - 1)], poses[static_cast<std::size_t>(s)]);
    ASSERT_TRUE(r.IsUsable()) << r.message;
    double worst = 0.0;
    for (int f = 0; f < c.points.NumFrames(); ++f) {
      worst = std::max(worst, (r.world_mm[static_cast<std::size_t>(f)] - truth.joint_centres_mm[static_cast<std::size_t>(s)][static_cast<std::size_t>(f)]).norm());
    }
    EXPECT_LT(worst, kFloatMm) << "joint " << s;
  }
}

TEST(JointCentreScore, HingeWithoutHingeFitsIsDegenerate) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, 1.0, 0.0).normalized();
  const JointPoses j = MakeJoint(200, 40.0, 3, &axis);
  JointCentreOptions o;
  o.fit_hinges = false;
  const JointCentre r = FitJointCentreScore(o, j.parent, j.child);
  EXPECT_EQ(r.status, JointStatus::kDegenerate);
  EXPECT_FALSE(r.IsUsable());
  EXPECT_FALSE(r.message.empty());
  EXPECT_LT(r.conditioning, 1e-8);
  EXPECT_TRUE(r.axis_in_child.hasNaN());
  // The free direction is the hinge axis, in the child frame (the axis is fixed by the rotation).
  EXPECT_GT(std::abs(r.weak_direction.dot(axis)), 1.0 - 1e-9);
  // The number kept for inspection lies on the axis: it is a joint point, just not a unique one.
  EXPECT_LT(r.rms_gap_mm, kExactMm);
}

TEST(JointCentreScore, HingeGivesItsAxisAndThePointNearestBothCentroids) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, 1.0, 0.0).normalized();
  const JointPoses j = MakeJoint(200, 40.0, 3, &axis);
  const JointCentre r = FitJointCentreScore(JointCentreOptions{}, j.parent, j.child);
  ASSERT_EQ(r.status, JointStatus::kHinge) << r.message;
  EXPECT_TRUE(r.IsUsable());
  EXPECT_TRUE(r.IsHinge());
  // MakeJoint turns the child about `axis` through c: the axis is the same line in both frames.
  EXPECT_GT(std::abs(r.axis_in_child.dot(axis)), 1.0 - 1e-9);
  EXPECT_GT(std::abs(r.axis_in_parent.dot(axis)), 1.0 - 1e-9);
  EXPECT_NEAR(r.axis_in_child.norm(), 1.0, 1e-12);
  // The expected point, by brute force: on the true axis through c_child, nearest the midpoint of
  // the child's origin and the mean of the parent's origin seen from the child.
  Eigen::Vector3d parent_origin = Eigen::Vector3d::Zero();
  for (std::size_t f = 0; f < j.child.world_from_segment.size(); ++f) {
    parent_origin += (j.child.world_from_segment[f].inverse() * j.parent.world_from_segment[f]).translation();
  }
  parent_origin /= static_cast<double>(j.child.world_from_segment.size());
  const Eigen::Vector3d expected = j.c_child + axis * axis.dot(0.5 * parent_origin - j.c_child);
  EXPECT_LT((r.centre_in_child - expected).norm(), kExactMm);
  // The point is fixed in both segments: the same in the parent's frame, and no gap anywhere.
  const Eigen::Vector3d expected_parent = j.c_parent + axis * axis.dot(expected - j.c_child);
  EXPECT_LT((r.centre_in_parent - expected_parent).norm(), kExactMm);
  EXPECT_LT(r.rms_gap_mm, kExactMm);
  // Exact poses: every bootstrap replicate finds the same axis.
  EXPECT_LT(r.axis_ci_deg, 1e-6);
  EXPECT_TRUE(r.has_covariance);
}

TEST(JointCentreScore, IllPosedCasesAreUnusable) {
  const JointPoses still = MakeJoint(200, 0.5, 4);
  const JointCentre a = FitJointCentreScore(JointCentreOptions{}, still.parent, still.child);
  EXPECT_EQ(a.status, JointStatus::kNoMotion);
  EXPECT_NE(a.message.find("deg"), std::string::npos);

  const JointPoses few = MakeJoint(10, 30.0, 5);
  EXPECT_EQ(FitJointCentreScore(JointCentreOptions{}, few.parent, few.child).status, JointStatus::kTooFewFrames);

  JointPoses nopose = MakeJoint(100, 30.0, 6);
  nopose.child.status = PoseStatus::kTooFewMarkers;
  nopose.child.message = "2 marker(s)";
  EXPECT_EQ(FitJointCentreScore(JointCentreOptions{}, nopose.parent, nopose.child).status, JointStatus::kNoPose);

  // Frames where one pose is missing do not count.
  JointPoses gappy = MakeJoint(100, 30.0, 7);
  for (int f = 0; f < 90; ++f) gappy.child.valid[static_cast<std::size_t>(f)] = 0;
  const JointCentre g = FitJointCentreScore(JointCentreOptions{}, gappy.parent, gappy.child);
  EXPECT_EQ(g.status, JointStatus::kTooFewFrames);
  EXPECT_EQ(g.frames_used, 10);
}

TEST(JointCentreScore, CovarianceMatchesTheSpreadOverTrials) {
  // Independent check of ceres::Covariance and its scaling: isotropic noise on the child's
  // position gives i.i.d. residuals, so the predicted covariance must match the empirical one.
  constexpr int kTrials = 300;
  constexpr double kNoiseMm = 1.0;
  constexpr double kRelativeTolerance = 0.25;  // the sd of a variance estimate from 300 draws is ~8 %
  std::vector<Eigen::Vector3d> estimates;
  Eigen::Matrix3d predicted = Eigen::Matrix3d::Zero();
  Eigen::Vector3d truth;
  for (int t = 0; t < kTrials; ++t) {
    const JointPoses j = MakeJoint(100, 20.0, 1000 + static_cast<std::uint64_t>(t), nullptr, kNoiseMm);
    const JointCentre r = FitJointCentreScore(JointCentreOptions{}, j.parent, j.child);
    ASSERT_TRUE(r.IsUsable());
    ASSERT_TRUE(r.has_covariance) << r.message;
    estimates.push_back(r.centre_in_child);
    predicted += r.covariance_child_mm2 / kTrials;
    truth = j.c_child;
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& e : estimates) mean += e / kTrials;
  Eigen::Matrix3d empirical = Eigen::Matrix3d::Zero();
  for (const auto& e : estimates) empirical += (e - mean) * (e - mean).transpose() / (kTrials - 1);
  EXPECT_LT((mean - truth).norm(), 3.0 * std::sqrt(empirical.trace() / kTrials));  // unbiased
  EXPECT_NEAR(empirical.trace(), predicted.trace(), kRelativeTolerance * predicted.trace());
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(empirical(k, k), predicted(k, k), kRelativeTolerance * predicted(k, k) + 0.05);
}

TEST(JointCentreScore, RobustLossResistsGrossOutliers) {
  JointPoses j = MakeJoint(300, 30.0, 8, nullptr, 0.5);
  std::mt19937_64 rng(9);
  for (int f = 0; f < 300; f += 20) {  // 5 % of frames with a 60 mm error (a swapped marker)
    j.child.world_from_segment[static_cast<std::size_t>(f)].translation() += Eigen::Vector3d(60.0, -40.0, 20.0);
  }
  JointCentreOptions plain, robust;
  robust.robust_loss_mm = 2.0;
  const double e_plain = (FitJointCentreScore(plain, j.parent, j.child).centre_in_child - j.c_child).norm();
  const double e_robust = (FitJointCentreScore(robust, j.parent, j.child).centre_in_child - j.c_child).norm();
  EXPECT_LT(e_robust, 1.0);
  EXPECT_LT(e_robust, 0.5 * e_plain);
}

// Points on a known sphere seen from a moving frame: the sphere fit recovers centre and radii.
TEST(JointCentreSphere, RecoversAKnownSphere) {
  const int frames = 200;
  const Eigen::Vector3d centre(20.0, -35.0, 60.0);
  const std::vector<double> radius = {150.0, 220.0};
  std::mt19937_64 rng(10);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  SegmentPoses posed;
  posed.valid.assign(frames, 1);
  posed.rms_mm.assign(frames, 0.0);
  Trajectories t(2, frames);
  for (int f = 0; f < frames; ++f) {
    const Eigen::Isometry3d w = RandomIsometry(rng, 0.3 * u(rng), 200.0);
    posed.world_from_segment.push_back(w);
    for (int m = 0; m < 2; ++m) {
      const Eigen::Vector3d dir = (Eigen::AngleAxisd(0.7 * u(rng), Eigen::Vector3d::UnitX()) *
                                   Eigen::AngleAxisd(0.7 * u(rng), Eigen::Vector3d::UnitY()) * Eigen::Vector3d(0, m ? 0.3 : 0.0, -1.0).normalized());
      t.SetPosition(m, f, w * (centre + radius[static_cast<std::size_t>(m)] * dir));
    }
  }
  // Trajectories hold float: compare with the float bound; the double path is the sphere fit itself.
  const JointCentre r = FitJointCentreSphere(JointCentreOptions{}, posed, t, {0, 1}, false);
  ASSERT_TRUE(r.IsUsable()) << r.message;
  EXPECT_EQ(r.method, JointMethod::kSphereInParent);
  EXPECT_LT((r.centre_in_parent - centre).norm(), kFloatMm);
  EXPECT_TRUE(r.centre_in_child.hasNaN());
  ASSERT_EQ(r.radii_mm.size(), 2u);
  EXPECT_NEAR(r.radii_mm[0], radius[0], kFloatMm);
  EXPECT_NEAR(r.radii_mm[1], radius[1], kFloatMm);
  EXPECT_TRUE(r.has_covariance);
}

// A group that does not move: the identity pose in every frame, no noise estimate.
SegmentPoses StillPoses(int frames) {
  SegmentPoses posed;
  posed.valid.assign(static_cast<std::size_t>(frames), 1);
  posed.rms_mm.assign(static_cast<std::size_t>(frames), 0.0);
  posed.world_from_segment.assign(static_cast<std::size_t>(frames), Eigen::Isometry3d::Identity());
  return posed;
}

TEST(JointCentreSphere, PlanarArcIsAHingeAndStillMarkerIsUnusable) {
  const int frames = 100;
  const SegmentPoses posed = StillPoses(frames);
  Trajectories arc(2, frames), still(1, frames);
  for (int f = 0; f < frames; ++f) {
    const double a = 0.8 * std::sin(0.1 * f);
    arc.SetPosition(0, f, Eigen::Vector3d(100.0 * std::sin(a), 30.0, -100.0 * std::cos(a)));
    arc.SetPosition(1, f, Eigen::Vector3d(60.0 * std::sin(a + 0.3), 50.0, -60.0 * std::cos(a + 0.3)));
    still.SetPosition(0, f, Eigen::Vector3d(0.0, 0.0, -100.0));
  }
  JointCentreOptions off;
  off.fit_hinges = false;
  const JointCentre p = FitJointCentreSphere(off, posed, arc, {0, 1}, false);
  EXPECT_EQ(p.status, JointStatus::kDegenerate);
  EXPECT_GT(std::abs(p.weak_direction.y()), 0.999);
  // Circles about the y axis through the origin; the point of the axis nearest the midpoint of
  // the posed origin and the markers' mean point (y = 40) is (0, 20, 0).
  const JointCentre h = FitJointCentreSphere(JointCentreOptions{}, posed, arc, {0, 1}, false);
  ASSERT_EQ(h.status, JointStatus::kHinge) << h.message;
  EXPECT_GT(std::abs(h.axis_in_parent.y()), 1.0 - 1e-9);
  EXPECT_TRUE(h.axis_in_child.hasNaN());
  EXPECT_LT((h.centre_in_parent - Eigen::Vector3d(0.0, 20.0, 0.0)).norm(), kFloatMm);
  ASSERT_EQ(h.radii_mm.size(), 2u);
  EXPECT_NEAR(h.radii_mm[0], 100.0, kFloatMm);
  EXPECT_NEAR(h.radii_mm[1], 60.0, kFloatMm);
  EXPECT_LT(h.rms_gap_mm, kFloatMm);
  EXPECT_LT((h.world_mm[7] - Eigen::Vector3d(0.0, 20.0, 0.0)).norm(), kFloatMm);
  const JointCentre s = FitJointCentreSphere(JointCentreOptions{}, posed, still, {0}, false);
  EXPECT_FALSE(s.IsUsable());
  EXPECT_FALSE(s.message.empty());
}

TEST(JointCentreSphere, ShortCapOfASphereIsNoHinge) {
  // A marker moving over a 2-D patch (3 deg either way) of a sphere of radius 100 mm: nearly
  // planar, so the sphere fit is degenerate, but no circle about the normal fits the patch.
  const int frames = 400;
  const SegmentPoses posed = StillPoses(frames);
  Trajectories cap(1, frames);
  for (int f = 0; f < frames; ++f) {
    const double a = 0.05 * std::sin(0.05 * f), b = 0.05 * std::sin(0.031 * f + 1.0);
    cap.SetPosition(0, f, (Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(b, Eigen::Vector3d::UnitY())) *
                              Eigen::Vector3d(0.0, 0.0, -100.0));
  }
  const JointCentre r = FitJointCentreSphere(JointCentreOptions{}, posed, cap, {0}, false);
  EXPECT_EQ(r.status, JointStatus::kDegenerate) << r.message;
  EXPECT_NE(r.message.find("not a hinge"), std::string::npos) << r.message;
  EXPECT_TRUE(r.axis_in_parent.hasNaN());
}

TEST(JointCentre, ChoosesTheEstimatorByPoses) {
  synth::RigidChainTruth truth;
  const Capture c = synth::GenerateRigidChain({.num_segments = 2, .markers_per_segment = 3, .seconds = 10.0}, &truth);
  const SegmentPoses parent = ComputeSegmentPoses(SegmentPosesOptions{}, c.points, {0, 1, 2}, 0);
  const SegmentPoses child = ComputeSegmentPoses(SegmentPosesOptions{}, c.points, {3, 4, 5}, 0);
  const SegmentPoses child_one = ComputeSegmentPoses(SegmentPosesOptions{}, c.points, {4}, 0);
  const SegmentPoses parent_two = ComputeSegmentPoses(SegmentPosesOptions{}, c.points, {0, 1}, 0);
  EXPECT_EQ(FitJointCentre(JointCentreOptions{}, parent, child, c.points).method, JointMethod::kScore);
  const JointCentre in_parent = FitJointCentre(JointCentreOptions{}, parent, child_one, c.points);
  EXPECT_EQ(in_parent.method, JointMethod::kSphereInParent);
  ASSERT_TRUE(in_parent.IsUsable()) << in_parent.message;
  const JointCentre in_child = FitJointCentre(JointCentreOptions{}, parent_two, child, c.points);
  EXPECT_EQ(in_child.method, JointMethod::kSphereInChild);
  ASSERT_TRUE(in_child.IsUsable()) << in_child.message;
  for (int f = 0; f < c.points.NumFrames(); f += 101) {
    const Eigen::Vector3d& truth_mm = truth.joint_centres_mm[1][static_cast<std::size_t>(f)];
    EXPECT_LT((in_parent.world_mm[static_cast<std::size_t>(f)] - truth_mm).norm(), kFloatMm * 10);
    EXPECT_LT((in_child.world_mm[static_cast<std::size_t>(f)] - truth_mm).norm(), kFloatMm * 10);
  }
  EXPECT_EQ(FitJointCentre(JointCentreOptions{}, parent_two, child_one, c.points).status, JointStatus::kNoPose);
}

}  // namespace
}  // namespace fbm

namespace fbm {
namespace {

// Two segments carrying four markers each (50 mm tetrahedra 150 mm either side of the joint),
// marker noise `noise_mm`, the child turning about one axis (hinge) or two (ball).
Trajectories JointMarkers(bool hinge, double amplitude_deg, double noise_mm, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  Eigen::Matrix3Xd tetra(3, 4);
  tetra << 1, 1, -1, -1, 1, -1, 1, -1, 1, -1, -1, 1;
  tetra *= 50.0 / std::sqrt(3.0);
  const int frames = 1000;
  Trajectories t(8, frames);
  const double a = amplitude_deg * M_PI / 180.0;
  for (int f = 0; f < frames; ++f) {
    Eigen::Isometry3d parent = Eigen::Isometry3d::Identity();
    parent.linear() = Eigen::AngleAxisd(0.3 * std::sin(0.013 * f), Eigen::Vector3d::UnitY()).toRotationMatrix();
    parent.translation() = Eigen::Vector3d(200.0 * std::sin(0.01 * f), 0.0, 1000.0);
    Eigen::Matrix3d rel = Eigen::AngleAxisd(a * std::sin(0.05 * f), Eigen::Vector3d::UnitX()).toRotationMatrix();
    if (!hinge) rel = rel * Eigen::AngleAxisd(a * std::sin(0.031 * f), Eigen::Vector3d::UnitY()).toRotationMatrix();
    Eigen::Isometry3d child = parent;
    child.linear() = parent.linear() * rel;
    for (int m = 0; m < 4; ++m) {
      t.SetPosition(m, f, parent * (Eigen::Vector3d(tetra.col(m)) + Eigen::Vector3d(0, 0, 150)) + noise_mm * Eigen::Vector3d(g(rng), g(rng), g(rng)));
      t.SetPosition(4 + m, f, child * (Eigen::Vector3d(tetra.col(m)) + Eigen::Vector3d(0, 0, -150)) + noise_mm * Eigen::Vector3d(g(rng), g(rng), g(rng)));
    }
  }
  return t;
}

// The true poses of JointMarkers' segments (origin at the joint).
Eigen::Isometry3d TrueJointMarkersPose(bool child, bool hinge, double amplitude_deg, int f) {
  const double a = amplitude_deg * M_PI / 180.0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(0.3 * std::sin(0.013 * f), Eigen::Vector3d::UnitY()).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(200.0 * std::sin(0.01 * f), 0.0, 1000.0);
  if (child) {
    Eigen::Matrix3d rel = Eigen::AngleAxisd(a * std::sin(0.05 * f), Eigen::Vector3d::UnitX()).toRotationMatrix();
    if (!hinge) rel = rel * Eigen::AngleAxisd(a * std::sin(0.031 * f), Eigen::Vector3d::UnitY()).toRotationMatrix();
    pose.linear() = pose.linear() * rel;
  }
  return pose;
}

// The fixed transform from a segment's estimated frame (its noisy reference shape's) to its true
// one: the mean over frames of true^-1 * estimated, rotation projected to the nearest.
Eigen::Isometry3d TrueFromEstimated(const SegmentPoses& est, bool child) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Zero();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  const int frames = static_cast<int>(est.valid.size());
  for (int f = 0; f < frames; ++f) {
    const Eigen::Isometry3d d = TrueJointMarkersPose(child, true, 40.0, f).inverse() * est.world_from_segment[static_cast<std::size_t>(f)];
    r += d.linear();
    t += d.translation();
  }
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = NearestRotation(r / frames);
  out.translation() = t / frames;
  return out;
}

TEST(JointCentreScore, NoisyHingeIsAHingeAndNoisyBallIsNot) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const Trajectories hinge = JointMarkers(true, 40.0, 0.5, seed);
    const SegmentPoses hp = ComputeSegmentPoses(SegmentPosesOptions{}, hinge, {0, 1, 2, 3}, 0);
    const SegmentPoses hc = ComputeSegmentPoses(SegmentPosesOptions{}, hinge, {4, 5, 6, 7}, 0);
    const JointCentre h = FitJointCentreScore(JointCentreOptions{}, hp, hc);
    EXPECT_EQ(h.status, JointStatus::kHinge) << "conditioning " << h.conditioning << " ratio " << h.weak_spread_ratio;
    EXPECT_GT(h.conditioning, 0.0);  // noise makes it look constrained: the ratio catches it
    EXPECT_LT(h.weak_spread_ratio, 1.5);
    // The hinge turns about x through the joint, 150 mm from each tetrahedron's centre; by
    // symmetry the point nearest both centroids is the joint itself (the true frames' origin).
    // Compared in the true frames: the estimated ones are the noisy reference shapes'.
    const Eigen::Isometry3d child_true = TrueFromEstimated(hc, true), parent_true = TrueFromEstimated(hp, false);
    const double child_deg = std::acos(std::min(1.0, std::abs((child_true.linear() * h.axis_in_child).x()))) * 180.0 / M_PI;
    const double parent_deg = std::acos(std::min(1.0, std::abs((parent_true.linear() * h.axis_in_parent).x()))) * 180.0 / M_PI;
    EXPECT_LT(child_deg, 0.1);
    EXPECT_LT(parent_deg, 0.1);
    EXPECT_LT((child_true * h.centre_in_child).norm(), 0.2);
    EXPECT_LT((parent_true * h.centre_in_parent).norm(), 0.2);
    // The interval is about the size of the error, neither zero nor degrees.
    EXPECT_GT(h.axis_ci_deg, 0.005);
    EXPECT_LT(h.axis_ci_deg, 0.5);
    EXPECT_LT(child_deg, h.axis_ci_deg);  // the interval covers the error (3 of 3 here)
    JointCentreOptions off;
    off.fit_hinges = false;
    EXPECT_EQ(FitJointCentreScore(off, hp, hc).status, JointStatus::kDegenerate);

    const Trajectories ball = JointMarkers(false, 10.0, 0.5, seed);
    const SegmentPoses bp = ComputeSegmentPoses(SegmentPosesOptions{}, ball, {0, 1, 2, 3}, 0);
    const SegmentPoses bc = ComputeSegmentPoses(SegmentPosesOptions{}, ball, {4, 5, 6, 7}, 0);
    const JointCentre b = FitJointCentreScore(JointCentreOptions{}, bp, bc);
    EXPECT_TRUE(b.IsUsable()) << b.message;
    EXPECT_GT(b.weak_spread_ratio, 3.0);
  }
}

}  // namespace
}  // namespace fbm

namespace fbm {
namespace {

TEST(JointCentreSphere, NoiseFreeRecoversTheCentreExactly) {
  // Integer points on a sphere of radius 50 mm (x^2 + y^2 + z^2 = 2500) are exact in float, so
  // the fit's own accuracy is seen: a cap of the sphere below its centre, static frame.
  const Eigen::Vector3d centre(20.0, -35.0, 60.0);
  std::vector<Eigen::Vector3d> cap;
  for (int x = -50; x <= 50; ++x) {
    for (int y = -50; y <= 50; ++y) {
      const int z2 = 2500 - x * x - y * y;
      const int z = static_cast<int>(std::lround(std::sqrt(std::max(z2, 0))));
      if (z2 >= 0 && z * z == z2 && z >= 25) cap.push_back(centre + Eigen::Vector3d(x, y, -z));
    }
  }
  ASSERT_GE(cap.size(), 20u);
  const int frames = static_cast<int>(cap.size());
  SegmentPoses posed;
  posed.valid.assign(static_cast<std::size_t>(frames), 1);
  posed.rms_mm.assign(static_cast<std::size_t>(frames), 0.0);
  posed.world_from_segment.assign(static_cast<std::size_t>(frames), Eigen::Isometry3d::Identity());
  Trajectories t(1, frames);
  for (int f = 0; f < frames; ++f) t.SetPosition(0, f, cap[static_cast<std::size_t>(f)]);
  JointCentreOptions o;
  o.min_frames = 10;
  const JointCentre r = FitJointCentreSphere(o, posed, t, {0}, false);
  ASSERT_TRUE(r.IsUsable()) << r.message;
  EXPECT_LT((r.centre_in_parent - centre).norm(), kExactMm);
  EXPECT_NEAR(r.radii_mm[0], 50.0, kExactMm);
  EXPECT_LT(r.rms_gap_mm, kExactMm);
}

}  // namespace
}  // namespace fbm
