#include "fbm/synth/synthesize.h"

#include <cmath>
#include <filesystem>
#include <map>

#include <gtest/gtest.h>

#include "fbm/core/error.h"
#include "fbm/io/capture_io.h"
#include "fbm/io/file.h"
#include "fbm/io/truth_io.h"
#include "fbm/stats/pairwise_ranges.h"
#include "tests/support/test_data.h"

namespace fbm::synth {
namespace {

SynthOptions Quiet(double seconds = 20) {
  SynthOptions o;
  o.motion.seconds = seconds;
  o.seed = 11;
  return o;
}

// A marker's position in its segment's frame at frame f.
Eigen::Vector3d InSegment(const SynthResult& r, int marker, int f) {
  const int s = r.body.markers[marker].segment;
  return r.truth.world_from_segment(f, s).inverse() * r.capture.points.Position(marker, f);
}

int MarkerIndex(const SynthResult& r, const std::string& label) { return r.capture.FindMarker(label); }

TEST(Synthesize, WithoutArtefactsSameSegmentMarkersAreRigid) {
  const SynthResult r = Synthesize(Quiet());
  const PairwiseRanges pr = ComputePairwiseRanges({}, r.capture.points);
  const auto& seg = r.truth.structure.marker_segment;
  // Within a segment the distance range is zero; across each joint some pair's range is large
  // (not every pair's: a marker on a hinge axis keeps its distance to the child).
  double within = 0;
  std::map<std::pair<int, int>, double> across;  // (parent, child) -> largest R^E
  for (int a = 0; a < r.capture.NumMarkers(); ++a) {
    for (int b = a + 1; b < r.capture.NumMarkers(); ++b) {
      if (seg[a] == seg[b]) {
        within = std::max(within, pr.distance_range(a, b));
      } else if (r.truth.anatomical_parent[seg[b]] == seg[a] || r.truth.anatomical_parent[seg[a]] == seg[b]) {
        double& x = across[{std::min(seg[a], seg[b]), std::max(seg[a], seg[b])}];
        x = std::max(x, pr.distance_range(a, b));
      }
    }
  }
  EXPECT_LT(within, 2e-3);  // float storage of positions only
  EXPECT_EQ(across.size(), r.body.segments.size() - 1);
  for (const auto& [joint, range] : across) EXPECT_GT(range, 10.0) << r.body.segments[joint.second].name;
}

TEST(Synthesize, RomStartsStillAndExercisesEveryJoint) {
  const SynthResult r = Synthesize(Quiet(60));
  const int still_frames = static_cast<int>(2.0 * 100);
  for (int f = 1; f < still_frames; ++f) EXPECT_EQ(r.capture.points.Position(0, f), r.capture.points.Position(0, 0));
  for (std::size_t s = 1; s < r.body.segments.size(); ++s) {
    const auto& a = r.truth.joint_angle_rad[s];
    EXPECT_GT(*std::max_element(a.begin(), a.end()), 0.3) << r.body.segments[s].name;  // > 17 degrees
  }
}

TEST(Synthesize, BreathingMovesTheChestWallByItsAmplitude) {
  SynthOptions o = Quiet();
  o.artefacts.breathing_mm = 5;
  const SynthResult r = Synthesize(o);
  auto amplitude = [&](const std::string& label) {
    const int m = MarkerIndex(r, label);
    double lo = 1e9, hi = -1e9;
    for (int f = 0; f < r.capture.NumFrames(); ++f) {
      const double x = InSegment(r, m, f).x();  // the thorax's anterior axis
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
    return 0.5 * (hi - lo);
  };
  EXPECT_NEAR(amplitude("STRN"), 5.0, 0.05);  // 20 s at 0.25 Hz: five full breaths
  EXPECT_NEAR(amplitude("C7"), 0.5, 0.01);    // the back: 10 %
  EXPECT_NEAR(amplitude("LASI"), 0.0, 1e-3);  // the pelvis does not breathe
}

TEST(Synthesize, SoftTissueArtefactFollowsTheJointAngle) {
  SynthOptions o = Quiet();
  o.artefacts.sta_mm_per_rad = 10;
  const SynthResult with = Synthesize(o);
  const SynthResult without = Synthesize(Quiet());
  const int m = MarkerIndex(with, "LTHI");
  const int s = with.body.markers[m].segment;
  // Displacement from the bone-fixed position, against the hip's rotation from rest.
  double sxx = 0, sxy = 0, syy = 0;
  for (int f = 0; f < with.capture.NumFrames(); ++f) {
    const double d = (InSegment(with, m, f) - InSegment(without, m, f)).norm();
    const double theta = with.truth.joint_angle_rad[s][f];
    sxx += theta * theta;
    sxy += theta * d;
    syy += d * d;
  }
  EXPECT_NEAR(sxy / sxx, 10.0, 0.01);                      // mm per rad, through the origin
  EXPECT_GT(sxy / std::sqrt(sxx * syy), 0.999);            // fully determined by the angle
  o.artefacts.sta_wobble_mm = 2;
  const SynthResult wobbly = Synthesize(o);
  double max_dev = 0;
  for (int f = 0; f < wobbly.capture.NumFrames(); ++f) {
    max_dev = std::max(max_dev, (InSegment(wobbly, m, f) - InSegment(with, m, f)).norm());
  }
  EXPECT_GT(max_dev, 1.0);
  EXPECT_LT(max_dev, 2.0 * std::sqrt(3.0) + 1e-3);
  // Markers on segments without STA stay put.
  const int head = MarkerIndex(with, "LFHD");
  EXPECT_LT((InSegment(with, head, 500) - InSegment(without, head, 500)).norm(), 1e-3);
}

// The noise of `noisy` against `clean`: its sd per coordinate and its lag-1 autocorrelation.
std::pair<double, double> NoiseStatistics(const SynthResult& clean, const SynthResult& noisy) {
  double ss = 0, lag = 0;
  long n = 0;
  for (int m = 0; m < clean.capture.NumMarkers(); ++m) {
    for (int f = 1; f < clean.capture.NumFrames(); ++f) {
      const Eigen::Vector3d e = noisy.capture.points.Position(m, f) - clean.capture.points.Position(m, f);
      const Eigen::Vector3d e0 = noisy.capture.points.Position(m, f - 1) - clean.capture.points.Position(m, f - 1);
      ss += e.squaredNorm();
      lag += e.dot(e0);
      ++n;
    }
  }
  return {std::sqrt(ss / (3.0 * n)), lag / ss};
}

TEST(Synthesize, NoiseHasItsSigmaAndCorrelation) {
  SynthOptions o = Quiet();
  o.artefacts.noise_mm = 0.5;
  const SynthResult clean = Synthesize(Quiet());
  const auto [sd, rho] = NoiseStatistics(clean, Synthesize(o));
  EXPECT_NEAR(sd, 0.5, 0.01);
  EXPECT_NEAR(rho, 0.0, 0.01);  // white
  o.artefacts.noise_correlation_s = 0.05;  // rho = exp(-0.01 / 0.05) = 0.819
  const auto [sd_ar, rho_ar] = NoiseStatistics(clean, Synthesize(o));
  EXPECT_NEAR(sd_ar, 0.5, 0.05);
  EXPECT_NEAR(rho_ar, std::exp(-0.2), 0.02);
}

TEST(Synthesize, OcclusionHasTheAskedFractionAndGapLength) {
  SynthOptions o = Quiet(60);
  o.artefacts.occluded_fraction = 0.1;
  o.artefacts.mean_gap_frames = 20;
  o.artefacts.dropout_markers = 2;
  const SynthResult r = Synthesize(o);
  long missing = 0, gaps = 0, total = 0;
  int never = 0;
  for (int m = 0; m < r.capture.NumMarkers(); ++m) {
    if (r.capture.points.NumValid(m) == 0) {
      ++never;
      continue;
    }
    for (int f = 0; f < r.capture.NumFrames(); ++f) {
      missing += !r.capture.points.IsValid(m, f);
      gaps += !r.capture.points.IsValid(m, f) && (f == 0 || r.capture.points.IsValid(m, f - 1));
      ++total;
    }
  }
  EXPECT_EQ(never, 2);
  EXPECT_NEAR(static_cast<double>(missing) / total, 0.1, 0.015);
  EXPECT_NEAR(static_cast<double>(missing) / gaps, 20.0, 2.0);
}

TEST(Synthesize, SwapsAndGhostsAreInTheTruth) {
  SynthOptions o = Quiet(10);
  o.artefacts.swaps = 3;
  o.artefacts.ghosts = 2;
  const SynthResult r = Synthesize(o);
  EXPECT_EQ(r.truth.swaps.size(), 3u);
  EXPECT_EQ(r.capture.NumMarkers(), 45);
  EXPECT_EQ(r.capture.labels.back(), "GHOST2");
  EXPECT_EQ(r.truth.structure.marker_segment.back(), -1);
  EXPECT_GT(r.capture.points.NumValid(44), 0);
  EXPECT_LT(r.capture.points.NumValid(44), r.capture.NumFrames() / 2);
}

TEST(Synthesize, TruthAgreesWithTheFilesAndSameSeedGivesSameBytes) {
  SynthOptions o = Quiet(5);
  o.artefacts.noise_mm = 0.5;
  o.artefacts.occluded_fraction = 0.05;
  const std::string d1 = testing::TempPath("synth1"), d2 = testing::TempPath("synth2");
  const SynthResult r = Synthesize(o);
  WriteSynthOutput(r, d1, "cap");
  WriteSynthOutput(Synthesize(o), d2, "cap");
  for (const char* f : {"cap.c3d", "cap.trc", "truth.json", "joint_centres.csv", "segment_poses.csv"}) {
    EXPECT_EQ(ReadFileBytes(d1 + "/" + f), ReadFileBytes(d2 + "/" + f)) << f;
  }
  const Capture c = ReadCapture(d1 + "/cap.c3d");
  const ReferenceStructure t = ReadTruthStructure(d1 + "/truth.json");
  ASSERT_EQ(c.labels, t.marker_labels);
  EXPECT_EQ(c.NumFrames(), 500);
  for (int m = 0; m < c.NumMarkers(); ++m) {
    for (int f = 0; f < c.NumFrames(); ++f) ASSERT_EQ(c.points.IsValid(m, f), r.capture.points.IsValid(m, f));
  }
  EXPECT_EQ(t.segment_names[t.root_segment], "head");
  EXPECT_EQ(t.segment_parent[t.FindMarker("LASI") >= 0 ? t.marker_segment[t.FindMarker("LASI")] : 0],
            t.marker_segment[t.FindMarker("STRN")]);  // re-rooted at the head: pelvis hangs from the thorax
  SynthOptions other = o;
  other.seed = 12;
  const std::string d3 = testing::TempPath("synth3");
  WriteSynthOutput(Synthesize(other), d3, "cap");
  EXPECT_NE(ReadFileBytes(d1 + "/cap.c3d"), ReadFileBytes(d3 + "/cap.c3d"));
}

TEST(Synthesize, GaitAndOtherBodies) {
  SynthOptions o = Quiet(4);
  o.motion.type = MotionType::kGait;
  const SynthResult human = Synthesize(o);
  const int pelvis = human.body.FindSegment("pelvis");
  const double travelled = human.truth.world_from_segment(human.truth.world_from_segment.NumFrames() - 1, pelvis).translation().x() -
                           human.truth.world_from_segment(0, pelvis).translation().x();
  EXPECT_NEAR(travelled, 1200 * (4 - 0.01), 1.0);
  o.body = "dog";
  EXPECT_EQ(Synthesize(o).capture.NumMarkers(), static_cast<int>(BuiltinBody("dog").markers.size()));
  o.body = "chain";
  o.chain_segments = 3;
  EXPECT_EQ(Synthesize(o).capture.NumMarkers(), 9);
  o.motion.type = MotionType::kStatic;
  const SynthResult still = Synthesize(o);
  EXPECT_EQ(still.capture.points.Position(0, 0), still.capture.points.Position(0, 399));
  o.artefacts.occluded_fraction = 2;
  EXPECT_THROW(Synthesize(o), Error);
}

}  // namespace
}  // namespace fbm::synth
