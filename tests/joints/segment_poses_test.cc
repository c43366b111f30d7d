#include "fbm/joints/segment_poses.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "fbm/core/error.h"
#include "fbm/stats/rigid_fit.h"
#include "fbm/synth/rigid_chain.h"
#include "tests/support/test_data.h"

namespace fbm {
namespace {

constexpr double kFloatMm = 1e-3;  // trajectories store float: 0.06 um at 2 m, summed over a fit

TEST(SegmentPoses, NoiseFreePosesReproduceTheMarkers) {
  synth::RigidChainTruth truth;
  const Capture c = synth::GenerateRigidChain({.num_segments = 3, .markers_per_segment = 4, .seconds = 5.0}, &truth);
  for (int s = 0; s < 3; ++s) {
    const std::vector<int> markers = testing::IndicesOf(truth.marker_segment, s);
    for (ReferenceShape ref : {ReferenceShape::kMostStaticFrame, ReferenceShape::kMeanShape}) {
      SegmentPosesOptions po;
      po.reference = ref;
      const SegmentPoses p = ComputeSegmentPoses(po, c.points, markers, 0);
      ASSERT_TRUE(p.IsUsable()) << p.message;
      EXPECT_EQ(p.NumValidFrames(), c.points.NumFrames());
      EXPECT_LT(p.MedianRmsMm(), kFloatMm);
      for (int f = 0; f < c.points.NumFrames(); f += 97) {
        for (std::size_t i = 0; i < markers.size(); ++i) {
          const Eigen::Vector3d predicted = p.world_from_segment[static_cast<std::size_t>(f)] * p.marker_in_segment.col(static_cast<Eigen::Index>(i));
          EXPECT_LT((predicted - c.points.Position(markers[i], f)).norm(), kFloatMm);
        }
      }
    }
  }
}

TEST(SegmentPoses, FramesWithTooFewMarkersAreMissing) {
  Capture c = synth::GenerateRigidChain({.num_segments = 1, .markers_per_segment = 4, .seconds = 2.0});
  // Frame 10: two markers missing (2 left); frame 20: one missing (3 left, still a pose).
  c.points.SetMissing(0, 10);
  c.points.SetMissing(1, 10);
  c.points.SetMissing(2, 20);
  c.points.SetMissing(3, 0);  // the preferred frame is incomplete: the nearest complete one is used
  const SegmentPoses p = ComputeSegmentPoses(SegmentPosesOptions{}, c.points, {0, 1, 2, 3}, 0);
  ASSERT_TRUE(p.IsUsable());
  EXPECT_EQ(p.reference_frame, 1);
  EXPECT_FALSE(p.valid[10]);
  EXPECT_TRUE(std::isnan(p.rms_mm[10]));
  EXPECT_TRUE(p.valid[20]);
  EXPECT_TRUE(p.valid[0]);  // three markers
  EXPECT_EQ(p.NumValidFrames(), c.points.NumFrames() - 1);
}

TEST(SegmentPoses, StatusesOfUnposableGroups) {
  Capture c = synth::GenerateRigidChain({.num_segments = 1, .markers_per_segment = 4, .seconds = 1.0});
  EXPECT_EQ(ComputeSegmentPoses(SegmentPosesOptions{}, c.points, {0, 1}, 0).status, PoseStatus::kTooFewMarkers);
  // Three collinear markers.
  Trajectories line(3, 30);
  for (int f = 0; f < 30; ++f) {
    for (int m = 0; m < 3; ++m) line.SetPosition(m, f, Eigen::Vector3d(10.0 * m, f, 0.0));
  }
  EXPECT_EQ(ComputeSegmentPoses(SegmentPosesOptions{}, line, {0, 1, 2}, 0).status, PoseStatus::kCollinear);
  // A marker never complete with the others.
  Trajectories gappy = c.points.SelectMarkers({0, 1, 2});
  for (int f = 0; f < gappy.NumFrames(); ++f) gappy.SetMissing(f % 3, f);
  EXPECT_EQ(ComputeSegmentPoses(SegmentPosesOptions{}, gappy, {0, 1, 2}, 0).status, PoseStatus::kNoCompleteFrame);
  std::string error;
  SegmentPosesOptions bad;
  bad.min_markers = 2;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_THROW(ComputeSegmentPoses(bad, c.points, {0, 1, 2}, 0), Error);
}

TEST(SegmentPoses, MeanShapeIsCloserToTheTrueShapeUnderNoise) {
  // With noise, one frame's shape carries that frame's noise; the Procrustes mean averages it out.
  const Capture clean = synth::GenerateRigidChain({.num_segments = 1, .markers_per_segment = 5, .seconds = 10.0, .seed = 11});
  const Capture noisy =
      synth::GenerateRigidChain({.num_segments = 1, .markers_per_segment = 5, .noise_mm = 1.0, .seconds = 10.0, .seed = 11});
  const std::vector<int> m = {0, 1, 2, 3, 4};
  const SegmentPoses truth = ComputeSegmentPoses(SegmentPosesOptions{}, clean.points, m, 0);
  auto shape_error = [&](ReferenceShape ref) {
    SegmentPosesOptions po;
    po.reference = ref;
    const SegmentPoses p = ComputeSegmentPoses(po, noisy.points, m, 0);
    // Shapes are compared up to a rigid motion.
    Eigen::Matrix3Xd a = p.marker_in_segment;
    Eigen::Matrix3Xd b = truth.marker_in_segment;
    return FitRigidTransform(a, b).rms_mm;
  };
  const double single = shape_error(ReferenceShape::kMostStaticFrame);
  const double mean = shape_error(ReferenceShape::kMeanShape);
  EXPECT_GT(single, 0.3);  // about the noise: 1 mm per coordinate
  EXPECT_LT(mean, 0.1);    // 1000 frames: about 1 / sqrt(1000) of it
}

}  // namespace
}  // namespace fbm

namespace fbm {
namespace {

// Markers of a tetrahedron (50 mm from its centre) carried by known poses, with noise.
struct KnownPoses {
  Trajectories points;
  std::vector<Eigen::Isometry3d> truth;
};

// An elongated, nearly flat cluster, so that the rotation noise differs between axes.
KnownPoses MakeKnownPoses(int frames, double noise_mm, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  Eigen::Matrix3Xd shape(3, 4);
  shape << 60, -60, 0, 0, 0, 0, 20, -10, 0, 0, 0, 15;
  KnownPoses k{Trajectories(4, frames), {}};
  for (int f = 0; f < frames; ++f) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = Eigen::AngleAxisd(0.5 * std::sin(0.01 * f), Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    t.translation() = Eigen::Vector3d(100.0 * std::cos(0.02 * f), 0.0, 1000.0);
    k.truth.push_back(t);
    for (int m = 0; m < 4; ++m) {
      k.points.SetPosition(m, f, t * Eigen::Vector3d(shape.col(m)) + noise_mm * Eigen::Vector3d(g(rng), g(rng), g(rng)));
    }
  }
  return k;
}

TEST(SegmentPoses, RotationNoiseMatchesTheActualPoseErrors) {
  // Independent check of rotation_noise_rad: the spread of the estimated rotations about the true ones.
  constexpr double kRelativeTolerance = 0.15;  // first-order formula and a 2000-frame sample
  const KnownPoses k = MakeKnownPoses(2000, 1.0, 21);
  const SegmentPoses p = ComputeSegmentPoses(SegmentPosesOptions{}, k.points, {0, 1, 2, 3}, 0);
  ASSERT_TRUE(p.IsUsable());
  // The true pose at frame 0 has no rotation, so the segment frame's axes are the body's (up to
  // the reference shape's error) and rotation errors compare axis by axis.
  std::vector<Eigen::Vector3d> err;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t f = 0; f < k.truth.size(); ++f) {
    // The reference shape has its own (constant) error; the spread about the mean is the noise.
    const Eigen::AngleAxisd e(k.truth[f].linear().transpose() * p.world_from_segment[f].linear());
    err.push_back(e.angle() * e.axis());
    mean += err.back() / static_cast<double>(k.truth.size());
  }
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& e : err) cov += (e - mean) * (e - mean).transpose() / static_cast<double>(err.size() - 1);
  EXPECT_LT((cov - p.rotation_covariance_rad2).norm(), kRelativeTolerance * p.rotation_covariance_rad2.norm())
      << "empirical\n" << cov << "\npredicted\n" << p.rotation_covariance_rad2;
  EXPECT_NEAR(p.marker_noise_mm, 1.0, 0.05);
  // The axes differ: about the long (x) axis the cluster is 4 times narrower than about z.
  EXPECT_GT(p.rotation_covariance_rad2(0, 0), 4.0 * p.rotation_covariance_rad2(2, 2));
  // Noise-free poses: no rotation noise.
  const KnownPoses clean = MakeKnownPoses(50, 0.0, 22);
  EXPECT_LT(ComputeSegmentPoses(SegmentPosesOptions{}, clean.points, {0, 1, 2, 3}, 0).RotationNoiseRad(), 1e-5);
}

}  // namespace
}  // namespace fbm
