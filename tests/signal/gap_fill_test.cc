#include "fbm/signal/gap_fill.h"

#include <cmath>

#include <gtest/gtest.h>

#include "fbm/core/error.h"
#include "fbm/synth/rigid_chain.h"
#include "tests/support/test_data.h"

namespace fbm {
namespace {

// The model of a chain's truth: one group per segment, parents as the truth.
FbmModel ChainModel(const Capture& cap, const synth::RigidChainTruth& truth) {
  return testing::ModelOfSegments(cap.labels, truth.marker_segment, truth.segment_parent);
}

struct Case {
  Capture complete, gapped;
  synth::RigidChainTruth truth;
  FbmModel model;
};

Case MakeCase(int markers_per_segment, double noise_mm) {
  Case c;
  c.complete = synth::GenerateRigidChain({.num_segments = 3, .markers_per_segment = markers_per_segment, .amplitude_deg = 30,
                                          .noise_mm = noise_mm, .seconds = 10, .seed = 4},
                                         &c.truth);
  c.gapped = c.complete;
  c.model = ChainModel(c.complete, c.truth);
  return c;
}

void Cut(Capture* cap, int marker, int first, int last) {
  for (int f = first; f <= last; ++f) cap->points.SetMissing(marker, f);
}

// Rigid markers without noise: the fill from three mates is the true position to float rounding,
// in a gap of a second in the middle and in gaps that touch the capture's first and last frames
// (one side of reference frames).
TEST(GapFill, RigidFillFromMatesIsExactWithoutNoise) {
  Case c = MakeCase(4, 0.0);
  Cut(&c.gapped, 1, 300, 399);
  Cut(&c.gapped, 5, 0, 49);
  Cut(&c.gapped, 10, 950, 999);
  const GapFillResult r = FillGaps(GapFillOptions{}, c.gapped.points, c.model, nullptr, 100.0);
  for (const auto& [m, a, b] : {std::tuple{1, 300, 399}, std::tuple{5, 0, 49}, std::tuple{10, 950, 999}}) {
    for (int f = a; f <= b; ++f) {
      ASSERT_EQ(r.MethodAt(m, f), FillMethod::kRigid) << m << " " << f;
      EXPECT_LT((r.filled.Position(m, f) - c.complete.points.Position(m, f)).norm(), 1e-3) << m << " " << f;
    }
  }
  EXPECT_EQ(r.markers[1].gaps, 1);
  EXPECT_EQ(r.markers[1].rigid, 100);
  EXPECT_EQ(r.markers[1].left, 0);
  // Measured samples are untouched.
  EXPECT_EQ(r.filled.Position(1, 299), c.gapped.points.Position(1, 299));
  EXPECT_EQ(r.MethodAt(1, 299), FillMethod::kMeasured);
}

// With noise, the error of a rigid fill stays near the noise (the reference shape averages
// `reference_frames` frames on each side).
TEST(GapFill, RigidFillErrorIsOfTheOrderOfTheNoise) {
  Case c = MakeCase(4, 0.5);
  Cut(&c.gapped, 6, 200, 499);
  const GapFillResult r = FillGaps(GapFillOptions{}, c.gapped.points, c.model, nullptr, 100.0);
  double sum2 = 0;
  for (int f = 200; f <= 499; ++f) sum2 += (r.filled.Position(6, f) - c.complete.points.Position(6, f)).squaredNorm();
  // The complete capture's own noise is 0.5 mm per axis (0.87 mm in 3-D); the fill's estimate of
  // the noise-free position adds the donors' noise through the fit.
  EXPECT_LT(std::sqrt(sum2 / 300), 2.0);
}

// Too few mates: three markers per segment leave two donors in the segment, one where a mate is
// missing too; the joint centres to the parent and the child (each carried by that group's
// pose) make four, or three, and the fill uses them.
TEST(GapFill, JointCentresAreDonorsWhenMatesAreTooFew) {
  Case c = MakeCase(3, 0.0);
  Cut(&c.gapped, 3, 400, 449);   // segment 1: S1M0 missing,
  Cut(&c.gapped, 4, 420, 429);   // S1M1 too for ten frames: one mate left there
  const ModelJoints joints = FitModelJoints(ModelJointsOptions{}, c.gapped.points, c.model);
  const GapFillResult without = FillGaps(GapFillOptions{}, c.gapped.points, c.model, nullptr, 100.0);
  const GapFillResult with = FillGaps(GapFillOptions{}, c.gapped.points, c.model, &joints, 100.0);
  for (int f = 400; f <= 449; ++f) {
    EXPECT_EQ(without.MethodAt(3, f), FillMethod::kMissing) << f;  // two mates: no rigid fill, 50 frames: no interpolation
    EXPECT_EQ(with.MethodAt(3, f), FillMethod::kJoint) << f;
    EXPECT_LT((with.filled.Position(3, f) - c.complete.points.Position(3, f)).norm(), 1.0) << f;
  }
  EXPECT_EQ(without.markers[3].left, 50);
  EXPECT_EQ(with.markers[3].joint, 50);
  EXPECT_EQ(with.markers[4].joint, 10);
}

// A lone marker (a group of one) moving on a straight line at constant speed: the cubic Hermite
// with the slopes of the neighbouring samples is the line; longer runs stay gaps.
TEST(GapFill, ShortRunsWithoutDonorsAreInterpolatedLongOnesStay) {
  Capture cap;
  cap.labels = {"A"};
  cap.rate_hz = 100;
  cap.points = Trajectories(1, 200);
  for (int f = 0; f < 200; ++f) cap.points.SetPosition(0, f, Eigen::Vector3d(1.5 * f, -2.0 * f + 10, 0.25 * f));
  FbmModel model;
  model.markers = {"A"};
  model.groups = {FbmGroup{0, {0}, 0, -1, {}}};
  Capture gapped = cap;
  Cut(&gapped, 0, 50, 57);    // 8 frames
  Cut(&gapped, 0, 100, 130);  // 31 frames
  const GapFillResult r = FillGaps(GapFillOptions{}, gapped.points, model, nullptr, 100.0);
  for (int f = 50; f <= 57; ++f) {
    ASSERT_EQ(r.MethodAt(0, f), FillMethod::kInterpolated);
    EXPECT_LT((r.filled.Position(0, f) - cap.points.Position(0, f)).norm(), 1e-3) << f;
  }
  for (int f = 100; f <= 130; ++f) EXPECT_EQ(r.MethodAt(0, f), FillMethod::kMissing);
  EXPECT_FALSE(r.filled.IsValid(0, 115));
  EXPECT_EQ(r.markers[0].gaps, 2);
  EXPECT_EQ(r.markers[0].interpolated, 8);
  EXPECT_EQ(r.markers[0].left, 31);
  GapFillOptions never;
  never.max_interpolation_frames = 0;
  EXPECT_EQ(FillGaps(never, gapped.points, model, nullptr, 100.0).markers[0].left, 39);
}

// Gaps over the limit stay whole, however many mates are seen.
TEST(GapFill, GapsOverTheLimitStayGaps) {
  Case c = MakeCase(4, 0.0);
  Cut(&c.gapped, 2, 100, 449);  // 3.5 s
  Cut(&c.gapped, 7, 100, 199);  // 1 s
  const GapFillResult r = FillGaps(GapFillOptions{}, c.gapped.points, c.model, nullptr, 100.0);
  EXPECT_EQ(r.markers[2].left, 350);
  EXPECT_EQ(r.markers[7].left, 0);
  GapFillOptions unlimited;
  unlimited.max_gap_seconds = 0;
  EXPECT_EQ(FillGaps(unlimited, c.gapped.points, c.model, nullptr, 100.0).markers[2].left, 0);
  GapFillOptions bad;
  bad.min_donors = 2;
  EXPECT_THROW(FillGaps(bad, c.gapped.points, c.model, nullptr, 100.0), Error);
}

// A marker whose mates are all missing at the same time has no donor: it is not filled from
// filled mates (nothing is invented from what was invented).
TEST(GapFill, FilledSamplesAreNeverDonors) {
  Case c = MakeCase(4, 0.0);
  for (int m : {4, 5, 6}) Cut(&c.gapped, m, 500, 599);  // three of segment 1's four markers
  const GapFillResult r = FillGaps(GapFillOptions{}, c.gapped.points, c.model, nullptr, 100.0);
  for (int m : {4, 5, 6}) EXPECT_EQ(r.markers[static_cast<std::size_t>(m)].left, 100) << m;
}

}  // namespace
}  // namespace fbm
