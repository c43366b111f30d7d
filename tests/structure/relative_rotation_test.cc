#include "fbm/structure/relative_rotation.h"

#include <cmath>
#include <string>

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

// A marker that slides +-6 mm along a line in the frame of a moving cluster (many periods, the
// reference frame at a peak of the slide): its displacement from the reference position reaches
// twice the amplitude, its spread about its median position the amplitude (the 99th percentile
// of |6 sin| is 6 sin(0.99 pi / 2)); a marker riding on the cluster spreads by nothing.
TEST(RelativeSpread, TheAmplitudeOfASlideWhereverTheReferenceFalls) {
  const int N = 2000;
  Trajectories t(5, N);
  const Eigen::Vector3d a_local[4] = {{0, 0, 0}, {80, 0, 0}, {0, 60, 0}, {0, 0, 70}};
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 2, 2) / 3.0;
  for (int f = 0; f < N; ++f) {
    const double s = static_cast<double>(f) / (N - 1);
    const Eigen::Isometry3d world_from_a =
        Eigen::Translation3d(300 * s, -50 * s, 900) * Eigen::AngleAxisd(2.0 * s, Eigen::Vector3d(0.3, 0.4, 0.87).normalized());
    for (int k = 0; k < 4; ++k) t.SetPosition(k, f, world_from_a * a_local[k]);
    // Phase pi / 2 at frame 0: the reference frame is at a peak.
    t.SetPosition(4, f, world_from_a * (Eigen::Vector3d(40, 40, 100) + 6.0 * std::cos(2 * M_PI * 37.3 * s) * axis));
  }
  const double amplitude_p99 = 6.0 * std::sin(0.99 * M_PI / 2);
  EXPECT_NEAR(ComputeRelativeSpread(t, {0, 1, 2, 3}, 4), amplitude_p99, 0.05);
  EXPECT_NEAR(ComputeRelativeDisplacement(t, {0, 1, 2, 3}, 4), 2 * amplitude_p99, 0.1);
  EXPECT_LT(ComputeRelativeSpread(t, {0, 1, 2}, 3), 1e-3);  // marker 3 rides on the cluster
  EXPECT_TRUE(std::isnan(ComputeRelativeSpread(t, {0, 1}, 4)));

  // From the cluster's poses: the very same double, with gaps in the marker, in the cluster and
  // at the poses' reference frame (where the direct computation starts elsewhere).
  for (int f = 0; f < N; f += 7) t.SetMissing(4, f);
  for (int f = 3; f < N; f += 31) t.SetMissing(1, f);
  const std::vector<int> cluster = {0, 1, 2, 3};
  for (int reference : {0, 14, 500}) {
    const ClusterPoses poses = ComputeClusterPoses(t, cluster, reference);
    ASSERT_GE(poses.reference_frame, 0);
    const double direct = ComputeRelativeSpread(t, cluster, 4, reference);
    EXPECT_FALSE(std::isnan(direct));
    EXPECT_EQ(ComputeRelativeSpread(t, poses, cluster, 4, reference), direct) << reference;
    const double displacement = ComputeRelativeDisplacement(t, cluster, 4, reference);
    EXPECT_FALSE(std::isnan(displacement));
    EXPECT_EQ(ComputeRelativeDisplacement(t, poses, cluster, 4, reference), displacement) << reference;
  }
  // Fewer than 20 usable frames (the marker at frames 2, 102, ... but 602 and 1302), with the
  // marker valid at the poses' reference frame (2): NaN both ways, from the poses too.
  Trajectories few = t;
  for (int f = 0; f < N; ++f) {
    if (f % 100 != 2) few.SetMissing(4, f);
  }
  const ClusterPoses poses = ComputeClusterPoses(few, cluster, 2);
  ASSERT_EQ(poses.reference_frame, 2);
  EXPECT_TRUE(std::isnan(ComputeRelativeDisplacement(few, cluster, 4, 2)));
  EXPECT_TRUE(std::isnan(ComputeRelativeDisplacement(few, poses, cluster, 4, 2)));
  EXPECT_TRUE(std::isnan(ComputeRelativeSpread(few, poses, cluster, 4, 2)));
  EXPECT_FALSE(t.IsValid(4, ComputeClusterPoses(t, cluster, 14).reference_frame));  // the fallback was taken

  // The poses do not depend on the threads that fit them.
  const ClusterPoses one = ComputeClusterPoses(t, cluster, 14, kMotionFrames, 1);
  for (int threads : {2, 3, 0}) {
    const ClusterPoses many = ComputeClusterPoses(t, cluster, 14, kMotionFrames, threads);
    EXPECT_EQ(many.frames, one.frames) << threads;
    EXPECT_EQ(many.reference_frame, one.reference_frame);
    ASSERT_EQ(many.reference_from_world.size(), one.reference_from_world.size());
    for (std::size_t i = 0; i < one.frames.size(); ++i) {
      EXPECT_TRUE(many.reference_from_world[i].matrix() == one.reference_from_world[i].matrix()) << threads << " " << i;
    }
  }
}

// From the fitted cluster's poses: the same result to the bit, for a second cluster of three
// and of two markers, either given first, with gaps in both and at the poses' reference frame
// (then the direct computation starts elsewhere and is what is returned), and for poses of
// other settings.
TEST(RelativeRotation, FromThePosesIsTheSame) {
  // Every field to the bit (RelativeRotation's ==), with the angle shown when they differ.
  auto expect_same = [](const RelativeRotation& a, const RelativeRotation& b, const std::string& what) {
    EXPECT_TRUE(a == b) << what << ": p99 " << a.p99_deg << " against " << b.p99_deg;
  };
  const std::vector<int> a = {0, 1, 2, 3};
  for (int b_markers : {3, 2}) {
    Trajectories t = Scene(true, b_markers);
    for (int f = 5; f < t.NumFrames(); f += 9) t.SetMissing(4, f);
    for (int f = 3; f < t.NumFrames(); f += 31) t.SetMissing(1, f);
    const std::vector<int> b = b_markers == 3 ? std::vector<int>{4, 5, 6} : std::vector<int>{4, 5};
    int from_poses = 0;
    for (int reference : {0, 5, 14, 250}) {
      const ClusterPoses poses = ComputeClusterPoses(t, a, reference);
      ASSERT_GE(poses.reference_frame, 0);
      from_poses += t.IsValid(4, poses.reference_frame);
      const std::string what = std::to_string(b_markers) + " markers, reference " + std::to_string(reference);
      const RelativeRotation direct = ComputeRelativeRotation(t, a, b, 0.3, reference);
      EXPECT_TRUE(direct.ok) << what;
      expect_same(ComputeRelativeRotation(t, poses, a, b, 0.3, reference), direct, what);
      if (b_markers == 2) expect_same(ComputeRelativeRotation(t, poses, b, a, 0.3, reference), ComputeRelativeRotation(t, b, a, 0.3, reference), what + " swapped");
      // Poses of other settings are not used.
      expect_same(ComputeRelativeRotation(t, ComputeClusterPoses(t, a, reference, 100), a, b, 0.3, reference), direct, what + ", 100 frames");
    }
    EXPECT_GE(from_poses, 2) << b_markers;                                                       // the poses served
    EXPECT_FALSE(t.IsValid(4, ComputeClusterPoses(t, a, 5).reference_frame)) << b_markers;    // and the fallback too
  }
}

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
