#include "fbm/structure/pipeline.h"

#include <cmath>

#include <gtest/gtest.h>

#include "fbm/core/error.h"
#include "fbm/synth/rigid_chain.h"

namespace fbm {
namespace {

std::string ErrorOf(const FbmOptions& o, const Capture& c) {
  try {
    InferFbm(o, c);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// The generator's truth, with segment s's markers at s*k .. s*k+k-1 and parent s - 1.
void ExpectChainRecovered(const FbmModel& m, const synth::RigidChainTruth& truth, int k) {
  const int S = static_cast<int>(truth.segment_parent.size());
  ASSERT_EQ(static_cast<int>(m.groups.size()), S);
  std::vector<int> group_of_segment(S, -1);
  for (const auto& g : m.groups) {
    ASSERT_EQ(static_cast<int>(g.markers.size()), k);
    const int s = truth.marker_segment[g.markers[0]];
    for (int marker : g.markers) ASSERT_EQ(truth.marker_segment[marker], s);
    group_of_segment[s] = g.id;
  }
  EXPECT_EQ(m.root_group, group_of_segment[0]);
  for (int s = 1; s < S; ++s) EXPECT_EQ(m.groups[group_of_segment[s]].parent, group_of_segment[s - 1]) << s;
}

// A chain of 4 segments x 3 markers with 30-degree joint motion and 0.3 mm noise: conditions in
// which the paper's method separates every segment (R^E of rigid pairs ~2 mm against > 30 mm
// across joints). Faster distal motion raises the coherence range of rigid pairs, and with 45
// degrees some seeds split the last segment: the method's own limit, measured by experiments.
TEST(Pipeline, RecoversARigidChainExactly) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    synth::RigidChainTruth truth;
    const Capture c = synth::GenerateRigidChain(
        {.num_segments = 4, .markers_per_segment = 3, .amplitude_deg = 30, .noise_mm = 0.3, .seconds = 20, .seed = seed}, &truth);
    // The chain hangs from a moving point, which the floor rule takes for a floor on the ceiling
    // (structure/vertical.h): its vertical is stated.
    FbmOptions o;
    o.vertical = VerticalRule::kGiven;
    const FbmResult r = InferFbm(o, c);
    SCOPED_TRACE("seed " + std::to_string(seed));
    ExpectChainRecovered(r.model, truth, 3);
    EXPECT_EQ(r.model.markers, c.labels);
    EXPECT_EQ(r.model.tdcb.size(), 12u);
    EXPECT_EQ(r.model.options["s_distance"], 1.0);
  }
}

TEST(Pipeline, PaperCosineOptionIsUsedAndRecorded) {
  // Eq. (2) as printed (sum of norms) is not a cosine; the option must reach the statistics.
  const Capture c = synth::GenerateRigidChain({.num_segments = 3, .amplitude_deg = 30, .noise_mm = 0.3, .seed = 2});
  FbmOptions paper;
  paper.ranges.cosine = CosineDenominator::kSumOfNorms;
  const FbmResult a = InferFbm({}, c), b = InferFbm(paper, c);
  EXPECT_EQ(b.model.options["cosine"], "sum");
  EXPECT_EQ(a.model.options["cosine"], "product");
  EXPECT_EQ(a.ranges.distance_range, b.ranges.distance_range);
  EXPECT_NE(a.ranges.coherence_range, b.ranges.coherence_range);
}

TEST(Pipeline, SameInputSameModel) {
  const Capture c = synth::GenerateRigidChain({.num_segments = 3, .noise_mm = 0.5, .seed = 4});
  const FbmModel a = InferFbm({}, c).model, b = InferFbm({}, c).model;
  EXPECT_EQ(a.distance_threshold.value, b.distance_threshold.value);
  ASSERT_EQ(a.groups.size(), b.groups.size());
  for (std::size_t g = 0; g < a.groups.size(); ++g) EXPECT_EQ(a.groups[g].markers, b.groups[g].markers);
}

// --threads: every step that shares work out (the ranges, the TDCB frame search, the mixtures'
// fits, auto's poses and rotation tests) gives the same model on 1, 2 and 3 threads. 9 000 frames,
// so that the frame search splits too.
TEST(Pipeline, ThreadsDoNotChangeTheModel) {
  const Capture c = synth::GenerateRigidChain(
      {.num_segments = 5, .markers_per_segment = 3, .amplitude_deg = 30, .noise_mm = 0.5, .seconds = 90, .seed = 6});
  for (const FbmMethod method : {FbmMethod::kPaper, FbmMethod::kAuto}) {
    std::vector<FbmResult> results;
    for (const int threads : {1, 2, 3}) {
      FbmOptions o;
      o.method = method;
      o.vertical = VerticalRule::kGiven;
      o.ranges.num_threads = o.tdcb.num_threads = o.gmm.num_threads = o.automatic.parts.num_threads = threads;
      results.push_back(InferFbm(o, c));
    }
    for (std::size_t i = 1; i < results.size(); ++i) {
      SCOPED_TRACE((method == FbmMethod::kPaper ? "paper, " : "auto, ") + std::to_string(i + 1) + " threads");
      const FbmModel &a = results[0].model, &b = results[i].model;
      const Eigen::MatrixXd &ra = results[0].ranges.distance_range, &rb = results[i].ranges.distance_range;
      ASSERT_EQ(ra.size(), rb.size());
      for (Eigen::Index e = 0; e < ra.size(); ++e) {
        EXPECT_TRUE(ra(e) == rb(e) || (std::isnan(ra(e)) && std::isnan(rb(e)))) << "R^E entry " << e;
      }
      EXPECT_EQ(a.distance_threshold.value, b.distance_threshold.value);
      EXPECT_EQ(a.coherence_threshold.value, b.coherence_threshold.value);
      EXPECT_EQ(a.root_group, b.root_group);
      EXPECT_EQ(a.static_frame, b.static_frame);
      ASSERT_EQ(a.groups.size(), b.groups.size());
      for (std::size_t g = 0; g < a.groups.size(); ++g) {
        EXPECT_EQ(a.groups[g].markers, b.groups[g].markers);
        EXPECT_EQ(a.groups[g].parent, b.groups[g].parent);
      }
      ASSERT_EQ(a.distance_threshold.components.size(), b.distance_threshold.components.size());
      for (std::size_t k = 0; k < a.distance_threshold.components.size(); ++k) {
        EXPECT_EQ(a.distance_threshold.components[k].mean, b.distance_threshold.components[k].mean);
        EXPECT_EQ(a.distance_threshold.components[k].sd, b.distance_threshold.components[k].sd);
      }
    }
  }
}

// Dropping a never-seen marker keeps every other marker's samples, label, description, residuals
// and camera masks in order, and the capture's metadata.
TEST(Pipeline, DroppingUnseenMarkersKeepsTheOthersWhole) {
  Capture c = synth::GenerateRigidChain({.num_segments = 2, .markers_per_segment = 3, .seconds = 2});
  c.source.path = "x.c3d";
  c.c3d_point_scale = 0.25;
  const int M = c.NumMarkers(), N = c.NumFrames();
  c.descriptions.clear();
  c.residual_steps.clear();
  c.camera_masks.clear();
  for (int m = 0; m < M; ++m) {
    c.descriptions.push_back("d" + std::to_string(m));
    for (int f = 0; f < N; ++f) {
      c.residual_steps.push_back(static_cast<std::uint8_t>((m * 7 + f) % 251));
      c.camera_masks.push_back(static_cast<std::uint8_t>((m + 3 * f) % 127));
    }
  }
  for (const int unseen : {0, 4, M - 1}) {
    Capture u = c;
    for (int f = 0; f < N; ++f) u.points.SetMissing(unseen, f);
    std::vector<std::string> dropped;
    const Capture kept = DropNeverSeenMarkers(u, &dropped);
    EXPECT_EQ(dropped, (std::vector<std::string>{c.labels[unseen]}));
    ASSERT_EQ(kept.NumMarkers(), M - 1);
    ASSERT_EQ(kept.NumFrames(), N);
    EXPECT_EQ(kept.source.path, "x.c3d");
    EXPECT_EQ(kept.rate_hz, c.rate_hz);
    EXPECT_EQ(kept.c3d_point_scale, 0.25);
    ASSERT_EQ(kept.residual_steps.size(), static_cast<std::size_t>((M - 1) * N));
    ASSERT_EQ(kept.camera_masks.size(), kept.residual_steps.size());
    for (int k = 0, m = 0; m < M; ++m) {
      if (m == unseen) continue;
      EXPECT_EQ(kept.labels[k], c.labels[m]);
      EXPECT_EQ(kept.descriptions[k], c.descriptions[m]);
      for (int f = 0; f < N; ++f) {
        ASSERT_EQ(kept.points.IsValid(k, f), c.points.IsValid(m, f));
        if (c.points.IsValid(m, f)) {
          ASSERT_EQ(kept.points.Position(k, f), c.points.Position(m, f));
        }
        ASSERT_EQ(kept.residual_steps[static_cast<std::size_t>(k) * N + f], c.residual_steps[static_cast<std::size_t>(m) * N + f]);
        ASSERT_EQ(kept.camera_masks[static_cast<std::size_t>(k) * N + f], c.camera_masks[static_cast<std::size_t>(m) * N + f]);
      }
      ++k;
    }
  }
}

TEST(Pipeline, RefusesInputItCannotUse) {
  Capture c = synth::GenerateRigidChain({.num_segments = 2, .markers_per_segment = 2, .seconds = 5});
  c.source.path = "x.c3d";
  Capture one = c;
  one.points = c.points.SelectMarkers({0});
  one.labels = {c.labels[0]};
  EXPECT_EQ(ErrorOf({}, one), "x.c3d: FBM needs at least 2 markers, the capture has 1");
  Capture unseen = c;
  for (int f = 0; f < c.NumFrames(); ++f) unseen.points.SetMissing(2, f);
  EXPECT_NE(ErrorOf({}, unseen).find("marker 'S1M0' is never seen"), std::string::npos);
  std::vector<std::string> dropped;
  const Capture kept = DropNeverSeenMarkers(unseen, &dropped);
  EXPECT_EQ(dropped, (std::vector<std::string>{"S1M0"}));
  EXPECT_EQ(kept.NumMarkers(), 3);
  EXPECT_EQ(ErrorOf({}, kept), "");
  Capture short_capture = c;
  short_capture.points = Trajectories(4, 10);
  EXPECT_NE(ErrorOf({}, short_capture).find("too few frames"), std::string::npos);
  Capture still = c;
  for (int m = 0; m < 4; ++m) {
    for (int f = 0; f < c.NumFrames(); ++f) still.points.SetPosition(m, f, c.points.Position(m, 0));
  }
  EXPECT_NE(ErrorOf({}, still).find("static capture"), std::string::npos);
}

}  // namespace
}  // namespace fbm

namespace fbm {
namespace {

TEST(Pipeline, UnknownPairsAreLeftOutOfEveryMixtureFit) {
  // Markers 0 and 1 are never seen together: their pair has no statistic and must not enter the
  // mixtures of either criterion, whichever selector fits them.
  Capture c = synth::GenerateRigidChain(
      {.num_segments = 4, .markers_per_segment = 3, .amplitude_deg = 30, .noise_mm = 0.3, .seconds = 20, .seed = 3});
  const int half = c.NumFrames() / 2;
  for (int f = 0; f < c.NumFrames(); ++f) c.points.SetMissing(f < half ? 0 : 1, f);
  for (const char* selector : {"bic", "fj", "fj-code", "fixed:2"}) {
    FbmOptions o;
    ASSERT_TRUE(ParseMixtureSelector(selector, &o.gmm));
    const FbmResult r = InferFbm(o, c);
    SCOPED_TRACE(selector);
    ASSERT_EQ(r.model.unknown_pairs, (std::vector<std::pair<int, int>>{{0, 1}}));
    EXPECT_EQ(r.model.distance_threshold.num_values, 65);  // 66 pairs of 12 markers, less one
    EXPECT_EQ(r.model.coherence_threshold.num_values, 65);
    EXPECT_EQ(r.model.distance_threshold.selector, selector);
    EXPECT_TRUE(std::isfinite(r.model.distance_threshold.value));
  }
}

}  // namespace
}  // namespace fbm
