#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "fbm/core/error.h"
#include "fbm/gmm/mixture_fit.h"
#include "fbm/gmm/threshold.h"
#include "fbm/structure/auto_inference.h"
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

// auto's threshold mixture runs on AutoOptions::kFastEmBins (1 000) equal-count bins above as
// many values: about 7 values per bin for the dense human's 7 140 pairs. Checked against the same
// fit on the raw values, on 7 000 values (log R^E) of five mixtures: well separated, overlapping,
// unequal weights, a lognormal rigid population with a heavy tail, and the dense human's own (a
// narrow rigid population of 4 %, jointed pairs in three broad ones). The same BIC selection; the
// lowest component within 0.05 of its sd in mean and 5 % in sd and weight; the crossing of the
// two lowest (auto's threshold) within 0.2 of the lowest's sd. Measured: at most 0.13 sd (it lies
// in the gap between the components, where bins are widest); 500 bins give 0.31 and 0.27 sd and
// 7.7 % in sd, which this test refuses (issue 11, fifteenth session: not kept).
TEST(AutoInference, BinnedThresholdMixtureMatchesTheRawFit) {
  const std::vector<std::vector<GaussianComponent>> cases = {
      {{0.3, 2.0, 0.5}, {0.4, 10.0, 1.0}, {0.3, 25.0, 3.0}},
      {{0.5, 5.0, 1.0}, {0.5, 8.0, 1.5}},
      {{0.05, 3.0, 0.4}, {0.95, 60.0, 20.0}},
      {{0.1, std::log(2.0), 0.4}, {0.9, std::log(80.0), 0.8}},
      {{0.04, 1.29, 0.02}, {0.07, 2.95, 0.9}, {0.3, 5.03, 0.57}, {0.59, 5.9, 0.4}}};
  for (std::size_t c = 0; c < cases.size(); ++c) {
    std::mt19937_64 rng(31 + c);
    std::vector<double> w;
    for (const auto& g : cases[c]) w.push_back(g.weight);
    std::discrete_distribution<int> pick(w.begin(), w.end());
    std::normal_distribution<double> z;
    std::vector<double> x(7000);
    for (double& v : x) {
      const auto& g = cases[c][pick(rng)];
      v = g.mean + g.sd * z(rng);
    }
    const MixtureFitOptions binned = AutoOptions{}.gmm;
    ASSERT_EQ(binned.em.max_support_points, AutoOptions::kFastEmBins);
    MixtureFitOptions raw = binned;
    raw.em.max_support_points = 0;
    const MixtureFit a = FitMixture(raw, x), b = FitMixture(binned, x);
    SCOPED_TRACE("case " + std::to_string(c));
    ASSERT_EQ(b.mixture.NumComponents(), a.mixture.NumComponents());
    const auto &g = a.mixture.components, &h = b.mixture.components;
    EXPECT_NEAR(h[0].mean, g[0].mean, 0.05 * g[0].sd);
    EXPECT_NEAR(h[0].sd, g[0].sd, 0.05 * g[0].sd);
    EXPECT_NEAR(h[0].weight, g[0].weight, 0.05 * g[0].weight);
    if (g.size() >= 2) {
      bool found_g = false, found_h = false;
      EXPECT_NEAR(WeightedDensityCrossing(h[0], h[1], &found_h), WeightedDensityCrossing(g[0], g[1], &found_g), 0.2 * g[0].sd);
      EXPECT_EQ(found_h, found_g);
    }
  }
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

// Auto judges pairs by R^E alone, so InferFbm skips R^c for it; computing R^c anyway
// (`keep_coherence_range`, for `fbm infer --matrices`) changes nothing it decides.
TEST(AutoInference, SkippingCoherenceChangesNothing) {
  synth::SynthOptions so;
  so.body = "human";
  so.motion.seconds = 20;
  so.artefacts = synth::DemoArtefacts();
  so.seed = 8;
  const synth::SynthResult s = synth::Synthesize(so);
  FbmOptions kept = AutoMethod();
  kept.keep_coherence_range = true;
  const FbmResult a = InferFbm(AutoMethod(), s.capture), b = InferFbm(kept, s.capture);
  EXPECT_TRUE(std::isnan(a.ranges.coherence_range(0, 1)));
  EXPECT_FALSE(std::isnan(b.ranges.coherence_range(0, 1)));
  EXPECT_EQ(a.ranges.distance_range, b.ranges.distance_range);
  ASSERT_EQ(a.model.groups.size(), b.model.groups.size());
  for (std::size_t g = 0; g < a.model.groups.size(); ++g) {
    EXPECT_EQ(a.model.groups[g].markers, b.model.groups[g].markers);
    EXPECT_EQ(a.model.groups[g].parent, b.model.groups[g].parent);
  }
  EXPECT_EQ(a.model.unassigned, b.model.unassigned);
  EXPECT_EQ(a.model.distance_threshold.value, b.model.distance_threshold.value);
  EXPECT_EQ(a.model.decisions, b.model.decisions);
  // The paper's method needs R^c: it is always computed there.
  FbmOptions paper;
  EXPECT_FALSE(std::isnan(InferFbm(paper, s.capture).ranges.coherence_range(0, 1)));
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

// `fbm synth` with the demo's artefacts (as experiment 04's conditions).
synth::SynthOptions DemoArtefacts(const std::string& body, std::uint64_t seed) {
  synth::SynthOptions so;
  so.body = body;
  so.artefacts = synth::DemoArtefacts();
  so.seed = seed;
  return so;
}

// `--auto-axis-markers bridge`: a knee or ankle marker on its hinge's axis keeps its distance to
// the parent part while the rest of its group turns about the joint, so it goes to the parent
// (the proximal segment, as Plug-in-Gait counts such landmarks) even where soft tissue makes it
// fit the distal group better, which `better` requires. Six human ROM captures with the demo's
// artefacts: with `bridge` clearly more of the six hinge-axis markers (KNE, ANK, ELB) per capture
// sit in a group led by their own segment.
TEST(AutoInference, BridgeRuleTakesHingeAxisMarkersToTheProximalPart) {
  int better_right = 0, bridge_right = 0;
  for (std::uint64_t seed : {1003, 1004, 1005, 1006, 1007, 1008}) {
    const synth::SynthResult s = synth::Synthesize(DemoArtefacts("human", seed));
    std::map<std::string, std::string> segment;
    for (std::size_t m = 0; m < s.capture.labels.size(); ++m) {
      segment[s.capture.labels[m]] = s.truth.structure.segment_names[s.truth.structure.marker_segment[m]];
    }
    auto right = [&](AxisMarkerRule rule) {
      FbmOptions o = AutoMethod();
      o.automatic.axis_markers = rule;
      const FbmModel m = InferFbm(o, s.capture).model;
      int n = 0;
      for (const auto& g : m.groups) {
        std::map<std::string, int> count;
        for (int k : g.markers) ++count[segment[m.markers[k]]];
        for (int k : g.markers) {
          const std::string& l = m.markers[k];
          const std::string suffix = l.substr(1);
          if (suffix != "KNE" && suffix != "ANK" && suffix != "ELB") continue;
          // Its own segment holds the most of the group's other markers.
          std::map<std::string, int> others = count;
          --others[segment[l]];
          int own = others[segment[l]], best = 0;
          for (const auto& [name, c] : others) best = std::max(best, c);
          n += own > 0 && own == best;
        }
      }
      return n;
    };
    const int b = right(AxisMarkerRule::kBetter), r = right(AxisMarkerRule::kBridge);
    better_right += b;
    bridge_right += r;
  }
  // Summed over the captures (one capture can go either way by a marker: the clang build's
  // captures differ from GCC's in the last bits); GCC: 30 against 23 of 36.
  EXPECT_GE(bridge_right, better_right + 3) << "bridge " << bridge_right << ", better " << better_right;
}

// The parent links `fbm score` counts correct, summed over captures, with one of auto's switches
// off and on (the structure before the parents is computed once), and the links the relink
// changed in each run.
struct LinksBothWays {
  int off_correct = 0, on_correct = 0, links = 0, off_relinks = 0, on_relinks = 0;
};
LinksBothWays CountLinksBothWays(const std::vector<synth::SynthOptions>& captures, bool AutoOptions::*flag) {
  LinksBothWays n;
  for (const synth::SynthOptions& so : captures) {
    const synth::SynthResult s = synth::Synthesize(so);
    FbmOptions o = AutoMethod();
    o.automatic.*flag = false;
    FbmResult off = InferFbm(o, s.capture);
    o.automatic.*flag = true;
    FbmResult on = off;
    InferFbmStructure(o, s.capture, nullptr, &on);
    n.off_correct += ScoreStructure(off.model, s.truth.structure).links_correct;
    const StructureScore b = ScoreStructure(on.model, s.truth.structure);
    n.on_correct += b.links_correct;
    n.links += b.links;
    n.off_relinks += off.model.decisions["joint_relinks"].get<int>();
    n.on_relinks += on.model.decisions["joint_relinks"].get<int>();
  }
  return n;
}

// `joint_relink`: on a poor range of motion (every joint at 0.4 of its excursion) R^E barely
// tells a thigh's true parent, the pelvis, from the back of the thorax (the lumbar joint moves
// little too), and the nearest-mean tree links thighs to the thorax; a joint between thigh and
// thorax leaves the lumbar joint's motion in the residual, and relinking by it fixes those links.
// Four captures, links counted as `fbm score` counts them (GCC: 52 against 47 of 57 correct).
TEST(AutoInference, JointRelinkGivesPartsTheParentTheirJointExplains) {
  std::vector<synth::SynthOptions> captures;
  for (std::uint64_t seed : {2001, 2002, 2003, 2004}) {
    captures.push_back(DemoArtefacts("human", seed));
    captures.back().motion.amplitude_scale = 0.4;
  }
  const LinksBothWays n = CountLinksBothWays(captures, &AutoOptions::joint_relink);
  EXPECT_EQ(n.off_relinks, 0);
  EXPECT_GT(n.on_relinks, 0);
  EXPECT_GE(n.on_correct, n.off_correct + 3) << "relinked " << n.on_correct << ", tree " << n.off_correct << " of " << n.links;
}

// `relink_turning_only`: in a dog's gait the trunk's parts barely turn against each other
// (the pelvis against the thorax 0.30 deg, averaged over 0.25 s: results/04_method_comparison/
// non_turning_parts), so their joint residual is their relative translation's and any pivot
// fits; weighing it hung the pelvis from the neck. Three captures (GCC: 54 against 51 of 54
// correct); the poor-ROM test above runs with the rule on, so it must keep relinking where
// parts do turn.
TEST(AutoInference, JointRelinkWeighsOnlyPartsThatTurn) {
  std::vector<synth::SynthOptions> captures;
  for (std::uint64_t seed : {3001, 3002, 3003}) {
    captures.push_back(DemoArtefacts("dog", seed));
    captures.back().motion.type = synth::MotionType::kGait;
  }
  const LinksBothWays n = CountLinksBothWays(captures, &AutoOptions::relink_turning_only);
  EXPECT_GE(n.on_correct, n.off_correct + 2) << "turning only " << n.on_correct << ", all " << n.off_correct << " of " << n.links;
}

// Complete linkage splits a body part with many skin markers into pieces (soft tissue moves each
// marker on its own, so some pair of a large part exceeds any limit); the pieces are close on
// average and do not turn against each other, so `rejoin_pieces` joins them again. The dense
// human of `fbm synth --body human-dense --noise 0.5 --breathing 5 --sta 10 --sta-wobble 2
// --occlusion 0.02 --seed 5` (measured: ARI 0.910 -> 0.989, 4 pieces joined).
TEST(AutoInference, RejoinsPiecesOfOneBodyPart) {
  const synth::SynthResult s = synth::Synthesize(DemoArtefacts("human-dense", 5));
  FbmOptions o = AutoMethod();
  o.automatic.linkage = Linkage::kComplete;
  // The clustering alone, as measured: without the axis-marker step and the local scale (with
  // it the joined ARI is 0.94-0.96 on this capture, by compiler: a knife-edge merge).
  o.automatic.axis_markers = AxisMarkerRule::kOff;
  o.automatic.local_scale = false;
  o.automatic.rejoin_pieces = false;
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

// `fbm synth --body human --amplitude 0.4 --artefacts demo --seed SEED` (experiment 04's poor
// ROM): the thorax's front (CLAV, STRN, a rigid core of two markers) slides over its back with
// the 5 mm of breathing, beyond the allowance of a capture whose joints move little. With
// `slide_min_noise` it joins the back (it moves without turning); the hands, two-marker cores
// too, turn at the wrist and stay apart; without it the front stays a group of its own.
TEST(AutoInference, PiecesThatSlideWithoutTurningJoin) {
  for (std::uint64_t seed : {2, 4}) {
    synth::SynthOptions so = DemoArtefacts("human", seed);
    so.motion.amplitude_scale = 0.4;
    const synth::SynthResult s = synth::Synthesize(so);
    auto group_of = [&](const FbmModel& m, const std::string& label) {
      const int marker = static_cast<int>(std::find(m.markers.begin(), m.markers.end(), label) - m.markers.begin());
      for (const FbmGroup& g : m.groups) {
        if (std::find(g.markers.begin(), g.markers.end(), marker) != g.markers.end()) return g.id;
      }
      return -1;
    };
    FbmOptions o = AutoMethod();
    o.automatic.slide_min_noise = 8;
    const FbmModel on = InferFbm(o, s.capture).model;
    o.automatic.slide_min_noise = 0;
    const FbmModel off = InferFbm(o, s.capture).model;
    SCOPED_TRACE("seed " + std::to_string(seed));
    EXPECT_GE(on.decisions["pieces_joined_sliding"].get<int>(), 1);
    EXPECT_EQ(group_of(on, "CLAV"), group_of(on, "C7"));
    EXPECT_EQ(group_of(on, "STRN"), group_of(on, "T10"));
    EXPECT_NE(group_of(on, "RHND"), group_of(on, "RWRA"));
    EXPECT_NE(group_of(on, "LFIN"), group_of(on, "LWRB"));
    EXPECT_EQ(off.decisions["pieces_joined_sliding"].get<int>(), 0);
    EXPECT_NE(group_of(off, "CLAV"), group_of(off, "C7"));
    EXPECT_GT(ScoreStructure(on, s.truth.structure).partition.adjusted_rand_index,
              ScoreStructure(off, s.truth.structure).partition.adjusted_rand_index + 0.03);
  }
}

// `fbm synth --body dog --motion gait --artefacts demo --seconds 30 --seed SEED`.
synth::SynthOptions DogGait(std::uint64_t seed) {
  synth::SynthOptions so = DemoArtefacts("dog", seed);
  so.motion.type = synth::MotionType::kGait;
  so.motion.seconds = 30;
  return so;
}

// Local scale: each marker's scale is its smallest R^E to any other marker (brute force over the
// ranges). On the dog's gait (`fbm synth --body dog --motion gait --artefacts demo`, 30 s) the
// thigh, crus and upper-arm markers carry 10 mm/rad of soft tissue on a body whose joints move
// less than a human's: under the global limits (the 8 % allowance is about 7 mm there, while
// their pairs on one bone vary by 9-15 mm) each is a group of its own; with the local scale
// the bones are whole (measured over seeds 1-4: mean ARI 0.73 -> 0.93).
TEST(AutoInference, LocalScaleKeepsSoftTissueMarkersOfOneBoneTogether) {
  double sum_with = 0, sum_without = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const synth::SynthResult s = synth::Synthesize(DogGait(seed));
    FbmOptions o = AutoMethod();
    const FbmResult with = InferFbm(o, s.capture);
    o.automatic.local_scale = false;
    FbmResult without = with;
    InferFbmStructure(o, s.capture, nullptr, &without);

    const Eigen::MatrixXd& RE = with.ranges.distance_range;
    const auto scales = with.model.decisions["local_scale_mm"].get<std::vector<double>>();
    ASSERT_EQ(scales.size(), s.capture.labels.size());
    for (int a = 0; a < RE.rows(); ++a) {
      double best = INFINITY;
      for (int b = 0; b < RE.rows(); ++b) {
        if (b != a && !std::isnan(RE(a, b))) best = std::min(best, RE(a, b));
      }
      EXPECT_DOUBLE_EQ(scales[a], best) << s.capture.labels[a];
    }
    EXPECT_GT(with.model.decisions["pairs_limited_by_local_scale"].get<int>(), 0);
    EXPECT_EQ(without.model.decisions["pairs_limited_by_local_scale"].get<int>(), 0);
    const double ari_with = ScoreStructure(with.model, s.truth.structure).partition.adjusted_rand_index;
    const double ari_without = ScoreStructure(without.model, s.truth.structure).partition.adjusted_rand_index;
    EXPECT_GT(ari_with, ari_without) << seed;
    EXPECT_LT(with.model.groups.size(), without.model.groups.size()) << seed;
    sum_with += ari_with, sum_without += ari_without;
  }
  EXPECT_GT(sum_with / 4, 0.90);
  EXPECT_LT(sum_without / 4, 0.80);
}

// The scores of the dog's gait (DogGait(seed)) with `base` applied to auto's defaults, and with
// `change` applied on top, the axis-marker step off in both so that the groups are the same
// (checked) and only the parents differ, and the joint relink off (it would correct the trees
// being compared).
std::pair<StructureScore, StructureScore> ParentsPaired(std::uint64_t seed, const std::function<void(AutoOptions&)>& base,
                                                        const std::function<void(AutoOptions&)>& change) {
  const synth::SynthResult s = synth::Synthesize(DogGait(seed));
  FbmOptions o = AutoMethod();
  o.automatic.axis_markers = AxisMarkerRule::kOff;
  o.automatic.joint_relink = false;
  base(o.automatic);
  const FbmResult first = InferFbm(o, s.capture);
  change(o.automatic);
  FbmResult second = first;
  InferFbmStructure(o, s.capture, nullptr, &second);
  EXPECT_EQ(first.model.groups.size(), second.model.groups.size());
  for (std::size_t g = 0; g < std::min(first.model.groups.size(), second.model.groups.size()); ++g) {
    EXPECT_EQ(first.model.groups[g].markers, second.model.groups[g].markers);
  }
  return {ScoreStructure(first.model, s.truth.structure), ScoreStructure(second.model, s.truth.structure)};
}

// The votes' spatial tie-break: a dog's gait moves its spine so little that R^E alone sends the
// pelvis or a limb to a part farther along the body (measured over seeds 1-4, 30 s: rooted
// accuracy 0.772 -> 0.865, edge F1 0.839 -> 0.909 with the default axis-marker step). The
// clustering is the same with and without; the axis-marker step, which moves markers to the
// parent, is off here so that the groups are too.
TEST(AutoInference, VotesPreferTheNearerOfCandidatesAlikeInRange) {
  double rooted_with = 0, rooted_without = 0, f1_with = 0, f1_without = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const auto [a, b] = ParentsPaired(
        seed, [](AutoOptions& x) { x.parents = ParentRule::kVotes; }, [](AutoOptions& x) { x.vote_distance_weight = 0; });
    EXPECT_GE(a.edge_f1, b.edge_f1) << seed;
    rooted_with += a.rooted_accuracy, rooted_without += b.rooted_accuracy, f1_with += a.edge_f1, f1_without += b.edge_f1;
  }
  EXPECT_GT(rooted_with, rooted_without + 0.2);  // summed over the 4 captures
  EXPECT_GT(f1_with, f1_without + 0.2);
}

// The nearest-mean weights against a hand computation: groups {0, 1}, {2}, {3, 4} with ranges
// chosen so that each marker's nearest partner in the other group is plain to see.
TEST(AutoInference, NearestMeanWeightsAverageEachMarkersNearestRangeOverBothGroups) {
  Eigen::MatrixXd r = Eigen::MatrixXd::Constant(5, 5, NAN);
  auto set = [&](int a, int b, double v) { r(a, b) = r(b, a) = v; };
  set(0, 2, 4), set(1, 2, 8);                            // group 0 to 1: nearest 4 and 8; back: 4
  set(0, 3, 10), set(0, 4, 2), set(1, 3, 6), set(1, 4, 12);  // group 0 to 2: 2, 6; back: 6, 2
  // groups 1 and 2: no known range
  const Eigen::MatrixXd w = NearestMeanWeights({{0, 1}, {2}, {3, 4}}, r);
  EXPECT_DOUBLE_EQ(w(0, 1), 0.5 * ((4.0 + 8.0) / 2 + 4.0));
  EXPECT_DOUBLE_EQ(w(1, 0), w(0, 1));
  EXPECT_DOUBLE_EQ(w(0, 2), 0.5 * ((2.0 + 6.0) / 2 + (6.0 + 2.0) / 2));
  EXPECT_TRUE(std::isinf(w(1, 2)));
  EXPECT_TRUE(std::isinf(w(2, 1)));
  EXPECT_TRUE(std::isinf(w(0, 0)));
}

// The nearest-mean tree against the votes on the dog's gait, the same groups (axis-marker step
// off): the votes, cast from the last group in TDCB order up, let a hind paw that comes before
// the pelvis in that order take the thorax and turn the whole hind leg around; the tree, which
// has no order, links the leg through the pelvis (experiment 04, 50 captures: rooted accuracy
// 0.772 -> 0.943).
TEST(AutoInference, NearestTreeLinksWhatTheVotesTurnAround) {
  double rooted_tree = 0, rooted_votes = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    ASSERT_EQ(AutoOptions{}.parents, ParentRule::kNearestTree);
    const auto [a, b] = ParentsPaired(seed, [](AutoOptions&) {}, [](AutoOptions& x) { x.parents = ParentRule::kVotes; });
    // Per capture the two may trade a link (GCC: tree 0.889-0.947, votes 0.737-0.947; clang's
    // rounding moves a group or two: tree 0.944-0.947, votes 0.722-1); the tree never falls far.
    EXPECT_GE(a.rooted_accuracy, 0.85) << seed << ": votes " << b.rooted_accuracy;
    rooted_tree += a.rooted_accuracy, rooted_votes += b.rooted_accuracy;
  }
  EXPECT_GT(rooted_tree, rooted_votes + 0.2);  // summed over the 4 captures (GCC +0.27, clang +0.43)
}

// A copy of `cap` with model outputs appended as points, as Plug-in-Gait writes them: the head's
// origin and three axis points (a frame built from the head markers, 100 mm axes) and a "joint
// centre" 40 mm from LKNE towards LTHI. Every point is computed from the noisy markers in every
// frame where its inputs are valid.
Capture WithComputedPoints(const Capture& cap) {
  const int M = cap.NumMarkers(), N = cap.NumFrames();
  const int lf = cap.FindMarker("LFHD"), rf = cap.FindMarker("RFHD"), lb = cap.FindMarker("LBHD"), rb = cap.FindMarker("RBHD");
  const int knee = cap.FindMarker("LKNE"), thigh = cap.FindMarker("LTHI");
  Capture out = cap;
  out.points = Trajectories(M + 5, N);
  for (int m = 0; m < M; ++m) {
    for (int f = 0; f < N; ++f) {
      if (cap.points.IsValid(m, f)) out.points.SetPosition(m, f, cap.points.Position(m, f));
    }
  }
  for (const char* l : {"HEDO", "HEDA", "HEDL", "HEDP", "LKJC"}) out.labels.push_back(l);
  out.descriptions.clear();
  out.residual_steps.clear();
  out.camera_masks.clear();
  const auto& p = cap.points;
  for (int f = 0; f < N; ++f) {
    if (p.IsValid(lf, f) && p.IsValid(rf, f) && p.IsValid(lb, f) && p.IsValid(rb, f)) {
      const Eigen::Vector3d o = (p.Position(lf, f) + p.Position(rf, f) + p.Position(lb, f) + p.Position(rb, f)) / 4;
      const Eigen::Vector3d front = (p.Position(lf, f) + p.Position(rf, f) - p.Position(lb, f) - p.Position(rb, f)).normalized();
      const Eigen::Vector3d left0 = p.Position(lf, f) + p.Position(lb, f) - p.Position(rf, f) - p.Position(rb, f);
      const Eigen::Vector3d left = (left0 - left0.dot(front) * front).normalized();
      const Eigen::Vector3d up = front.cross(left);
      out.points.SetPosition(M, f, o);
      out.points.SetPosition(M + 1, f, o + 100 * front);
      out.points.SetPosition(M + 2, f, o + 100 * left);
      out.points.SetPosition(M + 3, f, o + 100 * up);
    }
    if (p.IsValid(knee, f) && p.IsValid(thigh, f)) {
      out.points.SetPosition(M + 4, f, p.Position(knee, f) + 40 * (p.Position(thigh, f) - p.Position(knee, f)).normalized());
    }
  }
  return out;
}

// Model outputs written as points are recognised (their distances stay within float precision)
// and change nothing: the measured markers are grouped as in the capture without them; each
// computed point joins the group of the earlier point it keeps its distance to.
TEST(AutoInference, ComputedPointsChangeNothing) {
  const synth::SynthResult s = synth::Synthesize(DemoArtefacts("human", 3));
  const Capture with = WithComputedPoints(s.capture);
  const FbmResult a = InferFbm(AutoMethod(), s.capture), b = InferFbm(AutoMethod(), with);
  const int M = s.capture.NumMarkers();
  EXPECT_EQ(b.model.computed, (std::vector<int>{M + 1, M + 2, M + 3, M + 4}));  // HEDO stays, as the first
  EXPECT_TRUE(a.model.computed.empty());
  // The groups of the measured markers, as sets of labels.
  auto partition = [&](const FbmModel& m) {
    std::set<std::set<std::string>> p;
    for (const auto& g : m.groups) {
      std::set<std::string> labels;
      for (int k : g.markers) {
        if (k < M) labels.insert(m.markers[k]);
      }
      if (!labels.empty()) p.insert(labels);
    }
    return p;
  };
  EXPECT_EQ(partition(a.model), partition(b.model));
  auto group_of = [&](const FbmModel& m, const std::string& label) {
    for (const auto& g : m.groups) {
      for (int k : g.markers) {
        if (m.markers[k] == label) return g.id;
      }
    }
    return -1;
  };
  EXPECT_EQ(group_of(b.model, "HEDA"), group_of(b.model, "HEDO"));
  EXPECT_EQ(group_of(b.model, "LKJC"), group_of(b.model, "LKNE"));
  EXPECT_GE(group_of(b.model, "HEDO"), 0);
  for (const auto& g : b.model.groups) EXPECT_LT(g.initial, M + 1) << "a computed point is no group's initial marker";
}

// A noise-free capture keeps every distance exactly: that is not a capture of model outputs.
TEST(AutoInference, NoiseFreeCapturesHaveNoComputedPoints) {
  synth::RigidChainOptions c;
  c.noise_mm = 0.0;
  FbmOptions o = AutoMethod();
  o.vertical = VerticalRule::kGiven;
  const FbmResult r = InferFbm(o, synth::GenerateRigidChain(c, nullptr));
  EXPECT_TRUE(r.model.computed.empty());
  EXPECT_GT(r.model.groups.size(), 1u);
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
