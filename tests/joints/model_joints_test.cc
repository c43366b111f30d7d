#include "fbm/joints/model_joints.h"

#include <atomic>

#include <gtest/gtest.h>

#include "fbm/core/error.h"
#include "fbm/synth/rigid_chain.h"
#include "tests/support/test_data.h"

namespace fbm {
namespace {

constexpr double kFloatMm = 2e-3;  // poses from float trajectories

// The model the inference would give if it were right: one group per segment, the chain as tree.
FbmModel TruthModel(const Capture& c, const synth::RigidChainTruth& truth) {
  return testing::ModelOfSegments(c.labels, truth.marker_segment, truth.segment_parent);
}

struct Chain {
  Capture capture;
  synth::RigidChainTruth truth;
};

Chain MakeChain(int segments, double noise_mm, std::uint64_t seed) {
  Chain c;
  c.capture = synth::GenerateRigidChain(
      {.num_segments = segments, .amplitude_deg = 30.0, .noise_mm = noise_mm, .seconds = 10.0, .seed = seed}, &c.truth);
  return c;
}

TEST(ModelJoints, CorrectTreeIsNotFlaggedAndCentresMatchTheTruth) {
  const Chain c = MakeChain(5, 0.0, 1);
  const FbmModel m = TruthModel(c.capture, c.truth);
  const ModelJoints j = FitModelJoints(ModelJointsOptions{}, c.capture.points, m);
  EXPECT_TRUE(j.flagged_groups.empty());
  EXPECT_EQ(j.Parents(), c.truth.segment_parent);
  for (int s = 1; s < 5; ++s) {
    const GroupLink& l = j.links[static_cast<std::size_t>(s)];
    ASSERT_TRUE(l.joint.IsUsable()) << l.joint.message;
    EXPECT_EQ(l.best_candidate, s - 1);
    EXPECT_TRUE(l.joint.has_covariance);
    for (int f = 0; f < c.capture.points.NumFrames(); f += 211) {
      EXPECT_LT((l.joint.world_mm[static_cast<std::size_t>(f)] - c.truth.joint_centres_mm[static_cast<std::size_t>(s)][static_cast<std::size_t>(f)]).norm(),
                kFloatMm);
    }
    // Candidates exclude the group's own subtree.
    for (const JointCandidate& cand : l.candidates) EXPECT_LT(cand.group, s);
  }
}

TEST(ModelJoints, ProgressCountsEveryPairFit) {
  const Chain c = MakeChain(5, 0.3, 2);
  const FbmModel m = TruthModel(c.capture, c.truth);
  ModelJointsOptions o;
  std::atomic<int> fits{0};
  o.on_pair_fitted = [&] { ++fits; };
  const ModelJoints counted = FitModelJoints(o, c.capture.points, m), plain = FitModelJoints(ModelJointsOptions{}, c.capture.points, m);
  EXPECT_EQ(fits.load(), 5 * 4 / 2);
  EXPECT_EQ(ModelJointsToJson(counted, m, o).dump(), ModelJointsToJson(plain, m, o).dump());
}

TEST(ModelJoints, WrongLinksAreFlaggedAndRelinkRepairsThem) {
  const Chain c = MakeChain(5, 0.3, 2);
  FbmModel m = TruthModel(c.capture, c.truth);
  m.groups[3].parent = 1;  // skips segment 2; group 4 stays below 3
  const ModelJoints voted = FitModelJoints(ModelJointsOptions{}, c.capture.points, m);
  EXPECT_EQ(voted.flagged_groups, (std::vector<int>{3}));
  EXPECT_EQ(voted.links[3].best_candidate, 2);
  EXPECT_FALSE(voted.links[4].flagged);
  EXPECT_EQ(voted.links[3].parent, 1);  // voting stays the default
  EXPECT_FALSE(voted.links[3].flag_reason.empty());

  ModelJointsOptions o;
  o.relink = true;
  const ModelJoints relinked = FitModelJoints(o, c.capture.points, m);
  EXPECT_TRUE(relinked.relinked);
  EXPECT_EQ(relinked.Parents(), c.truth.segment_parent);
  EXPECT_TRUE(relinked.links[3].joint.IsUsable());
}

TEST(ModelJoints, RelinkFromAStar) {
  const Chain c = MakeChain(4, 0.3, 3);
  FbmModel m = TruthModel(c.capture, c.truth);
  for (std::size_t g = 1; g < m.groups.size(); ++g) m.groups[g].parent = 0;
  ModelJointsOptions o;
  o.relink = true;
  EXPECT_EQ(FitModelJoints(o, c.capture.points, m).Parents(), c.truth.segment_parent);
}

TEST(ModelJoints, SmallGroupsUseTheSphereFit) {
  const Chain c = MakeChain(3, 0.0, 4);
  FbmModel m = TruthModel(c.capture, c.truth);
  // Split the last segment into a one-marker and a two-marker group hanging from segment 1.
  const std::vector<int> last = m.groups[2].markers;
  m.groups[2].markers = {last[0]};
  FbmGroup extra;
  extra.id = 3;
  extra.parent = 1;
  extra.markers = {last[1], last[2]};
  extra.initial = last[1];
  m.groups.push_back(extra);
  const ModelJoints j = FitModelJoints(ModelJointsOptions{}, c.capture.points, m);
  EXPECT_EQ(j.poses[2].status, PoseStatus::kTooFewMarkers);
  EXPECT_EQ(j.links[2].joint.method, JointMethod::kSphereInParent);
  EXPECT_EQ(j.links[3].joint.method, JointMethod::kSphereInParent);
  ASSERT_TRUE(j.links[2].joint.IsUsable()) << j.links[2].joint.message;
  // Groups 2 and 3 have no pose, so their mutual fit is impossible: listed, not usable.
  bool listed = false;
  for (const JointCandidate& cand : j.links[3].candidates) {
    if (cand.group == 2) {
      listed = true;
      EXPECT_EQ(cand.status, JointStatus::kNoPose);
    }
  }
  EXPECT_TRUE(listed);
  for (int f = 0; f < c.capture.points.NumFrames(); f += 211) {
    EXPECT_LT((j.links[2].joint.world_mm[static_cast<std::size_t>(f)] - c.truth.joint_centres_mm[2][static_cast<std::size_t>(f)]).norm(), 10 * kFloatMm);
  }
}

TEST(ModelJoints, JsonHasTheDocumentedFields) {
  const Chain c = MakeChain(3, 0.3, 5);
  const FbmModel m = TruthModel(c.capture, c.truth);
  const ModelJointsOptions o;
  const nlohmann::json js = ModelJointsToJson(FitModelJoints(o, c.capture.points, m), m, o);
  EXPECT_EQ(js["schema"], "fbm-joints");
  ASSERT_EQ(js["joints"].size(), 2u);
  const auto& j = js["joints"][0];
  for (const char* key : {"child", "parent", "voted_parent", "method", "status", "usable", "centre_in_parent_mm",
                          "centre_in_child_mm", "axis_in_parent", "axis_in_child", "axis_ci_deg", "rms_gap_mm", "rom_deg", "conditioning", "covariance_child_mm2",
                          "candidates", "flagged"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(js["groups"].size(), 3u);
  EXPECT_EQ(js["groups"][0]["markers"].size(), 3u);
}

TEST(ModelJoints, MismatchedCaptureIsRefused) {
  const Chain c = MakeChain(3, 0.0, 6);
  FbmModel m = TruthModel(c.capture, c.truth);
  m.markers.pop_back();
  EXPECT_THROW(FitModelJoints(ModelJointsOptions{}, c.capture.points, m), Error);
}

}  // namespace
}  // namespace fbm
