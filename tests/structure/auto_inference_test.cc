#include <algorithm>
#include <cstdio>
#include <cmath>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "fbm/core/error.h"
#include "fbm/io/capture_io.h"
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

// Same input, same output.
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

// The small bodies of a lab's first test: a 3-segment chain of 9 markers (4 + 2 + 3), 0.05 to
// 1 mm noise, with and without 10 mm/rad soft tissue. Every seed of 50 per condition recovers the
// segments and the tree exactly, but for at most 5 %.
TEST(AutoInference, SmallChainsAreRecoveredExactly) {
  constexpr double kMinExactShare = 0.95;
  constexpr int kSeeds = 50;
  const int per_segment[3] = {4, 2, 3};
  for (const double noise : {0.05, 1.0}) {
    for (const double sta : {0.0, 10.0}) {
      int exact = 0;
      for (int seed = 1; seed <= kSeeds; ++seed) {
        synth::SynthOptions so;
        so.body = "chain";
        so.chain_segments = 3;
        so.chain_markers = 4;
        so.motion.seconds = 20;
        so.artefacts.noise_mm = noise;
        so.artefacts.sta_mm_per_rad = sta;
        so.seed = static_cast<std::uint64_t>(seed);
        const synth::SynthResult s = synth::Synthesize(so);
        // Keep 4, 2 and 3 markers of the three segments.
        std::vector<int> keep;
        std::vector<int> count(3, 0);
        for (int m = 0; m < s.capture.NumMarkers(); ++m) {
          const int seg = s.truth.structure.marker_segment[m];
          if (seg >= 0 && seg < 3 && count[seg] < per_segment[seg]) keep.push_back(m), ++count[seg];
        }
        Capture cap;
        cap.rate_hz = s.capture.rate_hz;
        cap.points = Trajectories(static_cast<int>(keep.size()), s.capture.NumFrames());
        ReferenceStructure truth = s.truth.structure;
        truth.marker_labels.clear();
        truth.marker_segment.clear();
        for (std::size_t k = 0; k < keep.size(); ++k) {
          cap.labels.push_back(s.capture.labels[keep[k]]);
          truth.marker_labels.push_back(s.truth.structure.marker_labels[keep[k]]);
          truth.marker_segment.push_back(s.truth.structure.marker_segment[keep[k]]);
          for (int f = 0; f < cap.NumFrames(); ++f) {
            if (s.capture.points.IsValid(keep[k], f)) cap.points.SetPosition(static_cast<int>(k), f, s.capture.points.Position(keep[k], f));
          }
        }
        FbmOptions o = AutoMethod();
        o.vertical = VerticalRule::kGiven;  // the chain hangs (structure/vertical.h)
        const StructureScore score = ScoreStructure(InferFbm(o, cap).model, truth);
        exact += score.partition.adjusted_rand_index > 1 - 1e-12 && score.edge_f1 > 1 - 1e-12;
      }
      EXPECT_GE(exact, kMinExactShare * kSeeds) << "noise " << noise << " mm, soft tissue " << sta << " mm/rad";
    }
  }
}

// A marker on a joint (at its centre, so on every axis through it) is one rigid body with both
// parts it links: it is listed as an axis marker, and the segments stay as they are.
TEST(AutoInference, MarkersOnAJointAreAxisMarkers) {
  synth::RigidChainOptions c;
  c.num_segments = 3;
  c.markers_per_segment = 3;
  c.noise_mm = 0.3;
  synth::RigidChainTruth truth;
  const Capture chain = synth::GenerateRigidChain(c, &truth);
  Capture cap = chain;
  const int M = chain.NumMarkers(), N = chain.NumFrames();
  cap.points = Trajectories(M + 1, N);
  std::mt19937_64 rng(2);
  std::normal_distribution<double> noise(0, 0.3);
  for (int f = 0; f < N; ++f) {
    for (int m = 0; m < M; ++m) cap.points.SetPosition(m, f, chain.points.Position(m, f));
    cap.points.SetPosition(M, f, truth.joint_centres_mm[1][f] + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  }
  cap.labels.push_back("JOINT1");
  FbmOptions o = AutoMethod();
  o.vertical = VerticalRule::kGiven;
  const FbmModel m = InferFbm(o, cap).model;
  EXPECT_EQ(m.axis_markers, std::vector<int>{M});
  ASSERT_EQ(m.groups.size(), 3u);
  for (const auto& g : m.groups) {
    std::set<int> segments;
    for (int k : g.markers) {
      if (k < M) segments.insert(truth.marker_segment[k]);
    }
    EXPECT_EQ(segments.size(), 1u);
  }
  const int joint_group = m.GroupOf(M);
  ASSERT_GE(joint_group, 0);
  std::set<int> beside;
  for (int k : m.groups[joint_group].markers) {
    if (k < M) beside.insert(truth.marker_segment[k]);
  }
  EXPECT_TRUE(beside.count(0) || beside.count(1)) << "the joint's marker rides on one of the two parts it links";
}

// The model as labels: its groups as sets of labels, its links as pairs of such sets.
struct LabelledModel {
  std::set<std::set<std::string>> groups;
  std::set<std::set<std::set<std::string>>> links;
  bool operator==(const LabelledModel&) const = default;
};
LabelledModel Labelled(const FbmModel& m) {
  LabelledModel l;
  std::vector<std::set<std::string>> g;
  for (const auto& group : m.groups) {
    std::set<std::string> labels;
    for (int k : group.markers) labels.insert(m.markers[k]);
    g.push_back(labels);
    l.groups.insert(labels);
  }
  for (const auto& group : m.groups) {
    if (group.parent >= 0) l.links.insert({g[group.id], g[group.parent]});
  }
  return l;
}

// Short human captures with the demo's artefacts, one per case.
synth::SynthResult PropertyCase(int k) {
  synth::SynthOptions so = DemoArtefacts(k % 2 ? "human" : "dog", 100 + static_cast<std::uint64_t>(k));
  so.motion.seconds = 8;
  return synth::Synthesize(so);
}

constexpr int kPropertyCases = 20;

// The same groups and tree whatever order the file lists the markers in.
TEST(AutoInferenceProperty, MarkerOrderDoesNotMatter) {
  for (int k = 0; k < kPropertyCases; ++k) {
    const synth::SynthResult s = PropertyCase(k);
    const Capture& cap = s.capture;
    std::vector<int> order(cap.NumMarkers());
    std::iota(order.begin(), order.end(), 0);
    std::mt19937_64 rng(static_cast<std::uint64_t>(k));
    std::shuffle(order.begin(), order.end(), rng);
    Capture shuffled = cap;
    shuffled.descriptions.clear();
    shuffled.residual_steps.clear();
    shuffled.camera_masks.clear();
    shuffled.points = Trajectories(cap.NumMarkers(), cap.NumFrames());
    for (int i = 0; i < cap.NumMarkers(); ++i) {
      shuffled.labels[i] = cap.labels[order[i]];
      for (int f = 0; f < cap.NumFrames(); ++f) {
        if (cap.points.IsValid(order[i], f)) shuffled.points.SetPosition(i, f, cap.points.Position(order[i], f));
      }
    }
    EXPECT_EQ(Labelled(InferFbm(AutoMethod(), cap).model), Labelled(InferFbm(AutoMethod(), shuffled).model)) << k;
  }
}

// The same groups and tree when the capture is turned and moved: every statistic is of distances
// and rigid fits. The vertical is given as the turned vertical, so that TDCB orders alike.
TEST(AutoInferenceProperty, RotationDoesNotMatter) {
  for (int k = 0; k < kPropertyCases; ++k) {
    const synth::SynthResult s = PropertyCase(k);
    std::mt19937_64 rng(static_cast<std::uint64_t>(k));
    std::normal_distribution<double> n;
    const Eigen::Matrix3d r = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
    Capture turned = s.capture;
    turned.points = s.capture.points.RigidlyMoved(r, Eigen::Vector3d(300 * n(rng), 300 * n(rng), 300 * n(rng)));
    FbmOptions a = AutoMethod(), b = AutoMethod();
    a.vertical = b.vertical = VerticalRule::kGiven;
    a.tdcb.up_direction = Eigen::Vector3d::UnitZ();
    b.tdcb.up_direction = r * Eigen::Vector3d::UnitZ();
    EXPECT_EQ(Labelled(InferFbm(a, s.capture).model).groups, Labelled(InferFbm(b, turned).model).groups) << k;
    EXPECT_EQ(Labelled(InferFbm(a, s.capture).model).links, Labelled(InferFbm(b, turned).model).links) << k;
  }
}

// The vertical orders TDCB, which names the groups and roots the tree, but decides no part and
// no link: the same groups and undirected links whichever axis is given as up.
TEST(AutoInferenceProperty, TheVerticalDecidesNoPart) {
  for (int k = 0; k < kPropertyCases; ++k) {
    const synth::SynthResult s = PropertyCase(k);
    std::vector<LabelledModel> models;
    for (const Eigen::Vector3d& up : std::vector<Eigen::Vector3d>{Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                                                   Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ()}) {
      FbmOptions o = AutoMethod();
      o.vertical = VerticalRule::kGiven;
      o.tdcb.up_direction = up;
      models.push_back(Labelled(InferFbm(o, s.capture).model));
    }
    for (std::size_t i = 1; i < models.size(); ++i) EXPECT_EQ(models[i], models[0]) << k << " axis " << i;
  }
}

// The same groups and tree from the capture stored as C3D, TRC or TSV (each read back as a user's
// file would be, with the default vertical: the formats' conventions differ, and decide no part).
TEST(AutoInferenceProperty, TheFileFormatDoesNotMatter) {
  const std::string dir = ::testing::TempDir();
  for (int k = 0; k < kPropertyCases; ++k) {
    const synth::SynthResult s = PropertyCase(k);
    std::vector<LabelledModel> models;
    for (const char* ext : {".c3d", ".trc", ".tsv"}) {
      const std::string path = dir + "/fbm_auto_format_" + std::to_string(k) + ext;
      WriteCapture(s.capture, path);
      models.push_back(Labelled(InferFbm(AutoMethod(), ReadCapture(path)).model));
      std::remove(path.c_str());
    }
    EXPECT_EQ(models[1], models[0]) << k << " TRC against C3D";
    EXPECT_EQ(models[2], models[0]) << k << " TSV against C3D";
  }
}

TEST(AutoInference, RejectsInvalidOptions) {
  FbmOptions o = AutoMethod();
  o.automatic.min_valid_fraction = 2;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  FbmOptions v = AutoMethod();
  v.automatic.parts.soft_tissue_mm = 0;
  EXPECT_FALSE(v.IsValid(&error));
  FbmOptions w = AutoMethod();
  w.automatic.parts.frame_percentile = 101;
  EXPECT_FALSE(w.IsValid(&error));
  synth::RigidChainOptions c;
  EXPECT_THROW(InferFbm(o, synth::GenerateRigidChain(c, nullptr)), Error);
}

}  // namespace
}  // namespace fbm
