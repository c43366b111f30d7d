#include "fbm/synth/rigid_chain.h"

#include <gtest/gtest.h>

#include "fbm/core/error.h"

namespace fbm::synth {
namespace {

// Rigid motion is computed in double, then stored as float: half an ulp at 4 m is 2.4e-4 mm per
// coordinate, so distances hold to about 1e-3 mm.
constexpr double kRigidTolerance_mm = 1e-3;

TEST(RigidChain, SameSegmentMarkersAreRigid) {
  RigidChainTruth truth;
  const Capture c = GenerateRigidChain({.num_segments = 3, .markers_per_segment = 3, .seconds = 5}, &truth);
  ASSERT_EQ(c.NumMarkers(), 9);
  ASSERT_EQ(c.NumFrames(), 500);
  for (int a = 0; a < 9; ++a) {
    for (int b = a + 1; b < 9; ++b) {
      if (truth.marker_segment[a] != truth.marker_segment[b]) continue;
      const double d0 = (c.points.Position(a, 0) - c.points.Position(b, 0)).norm();
      for (int f = 0; f < c.NumFrames(); ++f) {
        ASSERT_NEAR((c.points.Position(a, f) - c.points.Position(b, f)).norm(), d0, kRigidTolerance_mm);
      }
    }
  }
}

TEST(RigidChain, JointCentreIsFixedInBothSegments) {
  RigidChainTruth truth;
  const Capture c = GenerateRigidChain({.num_segments = 3, .markers_per_segment = 2, .seconds = 5}, &truth);
  for (int m = 0; m < c.NumMarkers(); ++m) {
    const int s = truth.marker_segment[m];
    for (int j : {s, s + 1}) {  // the proximal joint of s, and the joint to its child
      if (j >= 3) continue;
      const double d0 = (c.points.Position(m, 0) - truth.joint_centres_mm[j][0]).norm();
      for (int f = 0; f < c.NumFrames(); f += 7) {
        ASSERT_NEAR((c.points.Position(m, f) - truth.joint_centres_mm[j][f]).norm(), d0, kRigidTolerance_mm);
      }
    }
  }
  EXPECT_EQ(truth.segment_parent, (std::vector<int>{-1, 0, 1}));
}

TEST(RigidChain, MarkersOfDifferentSegmentsMove) {
  RigidChainTruth truth;
  const Capture c = GenerateRigidChain({.num_segments = 2, .markers_per_segment = 1, .seconds = 10}, &truth);
  double lo = 1e9, hi = 0;
  for (int f = 0; f < c.NumFrames(); ++f) {
    const double d = (c.points.Position(0, f) - c.points.Position(1, f)).norm();
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  EXPECT_GT(hi - lo, 20.0);  // a 45-degree joint moves a marker tens of mm relative to the other
}

TEST(RigidChain, SameSeedSameCaptureOtherSeedOther) {
  const RigidChainOptions o{.noise_mm = 0.5, .seconds = 2, .seed = 5};
  const Capture a = GenerateRigidChain(o), b = GenerateRigidChain(o);
  RigidChainOptions o2 = o;
  o2.seed = 6;
  const Capture c = GenerateRigidChain(o2);
  bool all_same = true, any_diff = false;
  for (int m = 0; m < a.NumMarkers(); ++m) {
    for (int f = 0; f < a.NumFrames(); ++f) {
      all_same &= a.points.Position(m, f) == b.points.Position(m, f);
      any_diff |= a.points.Position(m, f) != c.points.Position(m, f);
    }
  }
  EXPECT_TRUE(all_same);
  EXPECT_TRUE(any_diff);
}

TEST(RigidChain, InvalidOptionsAreRefused) {
  EXPECT_THROW(GenerateRigidChain({.num_segments = 0}), Error);
  EXPECT_THROW(GenerateRigidChain({.noise_mm = -1}), Error);
}

}  // namespace
}  // namespace fbm::synth
