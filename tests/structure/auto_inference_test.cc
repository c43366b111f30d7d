#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "fbm/core/error.h"
#include "fbm/structure/pipeline.h"
#include "fbm/structure/score.h"
#include "fbm/synth/rigid_chain.h"
#include "fbm/synth/synthesize.h"

namespace fbm {
namespace {

FbmOptions AutoMethod() {
  FbmOptions o;
  o.method = FbmMethod::kAuto;
  return o;
}

// Rigid chains (the generator's truth): auto recovers every segment and the tree exactly,
// including the faster 45-degree chains on which the paper's scan splits segments.
TEST(AutoInference, RecoversRigidChainsExactly) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    synth::RigidChainOptions c;
    c.num_segments = 5;
    c.markers_per_segment = 3;
    c.amplitude_deg = 45;
    c.noise_mm = 0.5;
    c.seed = seed;
    synth::RigidChainTruth truth;
    const Capture cap = synth::GenerateRigidChain(c, &truth);
    FbmOptions o = AutoMethod();
    o.vertical = VerticalRule::kGiven;  // the chain hangs (structure/vertical.h)
    const FbmResult r = InferFbm(o, cap);
    ASSERT_EQ(r.model.groups.size(), 5u) << seed;
    for (const auto& g : r.model.groups) {
      for (int m : g.markers) EXPECT_EQ(truth.marker_segment[m], truth.marker_segment[g.markers[0]]) << seed;
    }
    for (const auto& g : r.model.groups) {
      const int s = truth.marker_segment[g.markers[0]];
      if (g.parent < 0) {
        EXPECT_EQ(s, 0);
      } else {
        EXPECT_EQ(truth.marker_segment[r.model.groups[g.parent].markers[0]], truth.segment_parent[s]) << seed;
      }
    }
    EXPECT_EQ(r.model.method, "auto");
    EXPECT_TRUE(r.model.unassigned.empty());
    ASSERT_EQ(r.model.marker_noise_mm.size(), cap.labels.size());
    EXPECT_NEAR(r.model.marker_noise_mm[0], 0.5, 0.05);
  }
}

// Ghost markers (seen for moments, near the body) end in `unassigned`, not in groups.
TEST(AutoInference, GhostsAreUnassigned) {
  synth::SynthOptions o;
  o.body = "chain";
  o.chain_segments = 4;
  o.chain_markers = 3;
  o.motion.seconds = 30;
  o.artefacts.noise_mm = 0.5;
  o.artefacts.ghosts = 3;
  o.seed = 4;
  const synth::SynthResult s = synth::Synthesize(o);
  const FbmResult r = InferFbm(AutoMethod(), s.capture);
  ASSERT_EQ(r.model.unassigned.size(), 3u);
  for (int m : r.model.unassigned) EXPECT_EQ(s.truth.structure.marker_segment[m], -1) << r.model.markers[m];
  EXPECT_EQ(r.model.groups.size(), 4u);
}

// Same input, same output (the mixtures are seeded).
TEST(AutoInference, Reproducible) {
  synth::RigidChainOptions c;
  c.noise_mm = 0.5;
  const Capture cap = synth::GenerateRigidChain(c, nullptr);
  const FbmResult a = InferFbm(AutoMethod(), cap), b = InferFbm(AutoMethod(), cap);
  ASSERT_EQ(a.model.groups.size(), b.model.groups.size());
  for (std::size_t g = 0; g < a.model.groups.size(); ++g) {
    EXPECT_EQ(a.model.groups[g].markers, b.model.groups[g].markers);
    EXPECT_EQ(a.model.groups[g].parent, b.model.groups[g].parent);
  }
}

// The scoring counts an unassigned marker of a real segment as a group of its own: a method
// cannot raise its ARI by leaving hard markers out.
TEST(AutoInference, ScoringPenalisesUnassignedBodyMarkers) {
  FbmModel m;
  m.markers = {"A", "B", "C", "D"};
  m.groups = {{0, {0, 1, 2}, 0, -1, {}}};
  m.unassigned = {3};
  ReferenceStructure t;
  t.marker_labels = m.markers;
  t.marker_segment = {0, 0, 0, 0};
  t.segment_names = {"s"};
  t.segment_parent = {-1};
  const StructureScore s = ScoreStructure(m, t);
  EXPECT_EQ(s.markers_scored, 4);
  EXPECT_LT(s.partition.adjusted_rand_index, 1.0);
}

// Complete linkage splits a body part with many skin markers into pieces (soft tissue moves each
// marker on its own, so some pair of a large part exceeds any limit); the pieces are close on
// average and do not turn against each other, so `rejoin_pieces` joins them again. The dense
// human of `fbm synth --body human-dense --noise 0.5 --breathing 5 --sta 10 --sta-wobble 2
// --occlusion 0.02 --seed 5` (measured: ARI 0.910 -> 0.989, 4 pieces joined).
TEST(AutoInference, RejoinsPiecesOfOneBodyPart) {
  synth::SynthOptions so;
  so.body = "human-dense";
  so.artefacts.noise_mm = 0.5;
  so.artefacts.breathing_mm = 5;
  so.artefacts.sta_mm_per_rad = 10;
  so.artefacts.sta_wobble_mm = 2;
  so.artefacts.occluded_fraction = 0.02;
  so.seed = 5;
  const synth::SynthResult s = synth::Synthesize(so);
  FbmOptions o = AutoMethod();
  o.automatic.linkage = Linkage::kComplete;
  FbmResult split = InferFbm(o, s.capture);
  o.automatic.rejoin_pieces = true;
  FbmResult joined = split;
  InferFbmStructure(o, s.capture, nullptr, &joined);
  const double ari_split = ScoreStructure(split.model, s.truth.structure).partition.adjusted_rand_index;
  const double ari_joined = ScoreStructure(joined.model, s.truth.structure).partition.adjusted_rand_index;
  EXPECT_GT(joined.model.decisions["pieces_rejoined"].get<int>(), 0);
  EXPECT_LT(joined.model.groups.size(), split.model.groups.size());
  EXPECT_GT(ari_joined, ari_split + 0.03);
  EXPECT_GT(ari_joined, 0.95);
  EXPECT_EQ(split.model.decisions["pieces_rejoined"].get<int>(), 0);
}

TEST(AutoInference, RejectsInvalidOptions) {
  FbmOptions o = AutoMethod();
  o.automatic.min_valid_fraction = 2;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  FbmOptions v = AutoMethod();
  v.automatic.max_share_above = -0.1;
  EXPECT_FALSE(v.IsValid(&error));
  synth::RigidChainOptions c;
  EXPECT_THROW(InferFbm(o, synth::GenerateRigidChain(c, nullptr)), Error);
}

}  // namespace
}  // namespace fbm
