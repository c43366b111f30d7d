#include "fbm/signal/artefact_check.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "fbm/core/error.h"
#include "fbm/synth/rigid_chain.h"
#include "tests/support/test_data.h"

namespace fbm {
namespace {

// A chain of rigid segments (0.5 mm noise, 10 s at 100 Hz) and the model of its true segments.
struct Chain {
  Capture cap;
  synth::RigidChainTruth truth;
  FbmModel model;
};

Chain MakeChain(int markers_per_segment) {
  Chain c;
  c.cap = synth::GenerateRigidChain({.num_segments = 3, .markers_per_segment = markers_per_segment, .amplitude_deg = 30,
                                     .noise_mm = 0.5, .seconds = 10, .seed = 7},
                                    &c.truth);
  c.model = testing::ModelOfSegments(c.cap.labels, c.truth.marker_segment, c.truth.segment_parent);
  return c;
}

void Displace(Trajectories* t, int marker, int first, int last, const Eigen::Vector3d& d) {
  for (int f = first; f <= last; ++f) t->SetPosition(marker, f, t->Position(marker, f) + d);
}

TEST(ArtefactCheck, CleanCaptureHasNoFindings) {
  const Chain c = MakeChain(4);
  const ArtefactCheckResult r = CheckArtefacts(ArtefactCheckOptions{}, c.cap.points, c.model);
  EXPECT_TRUE(r.findings.empty()) << r.findings.size() << " findings, first: " << r.findings[0].evidence;
  EXPECT_EQ(r.checked_markers, 12);
  EXPECT_TRUE(r.unchecked.empty());
  EXPECT_EQ(r.off_frames, 0);
}

void Swap(Trajectories* t, int a, int b, int first, int last) {
  for (int f = first; f <= last; ++f) {
    const Eigen::Vector3d pa = t->Position(a, f), pb = t->Position(b, f);
    t->SetPosition(a, f, pb);
    t->SetPosition(b, f, pa);
  }
}

// Each kind of event put into the capture is found, with its markers, kind and frames (five
// markers per segment; displacements along axes the mates' directions see).
TEST(ArtefactCheck, FindsSwapJumpSlideAndSpikeWhereTheyAre) {
  Chain c = MakeChain(5);
  Trajectories& t = c.cap.points;
  Swap(&t, 1, 11, 300, 349);                                                 // segments 0 and 2
  Displace(&t, 6, 500, 599, Eigen::Vector3d(80, 0, 0));                     // a jump
  for (int f = 600; f < 1000; ++f) {  // a slide to 40 mm over 1 s, held (less than half the capture)
    Displace(&t, 13, f, f, std::min(1.0, (f - 600) / 100.0) * Eigen::Vector3d(0, 40, 0));
  }
  Displace(&t, 2, 700, 701, Eigen::Vector3d(0, 0, 30));                     // a spike
  const ArtefactCheckResult r = CheckArtefacts(ArtefactCheckOptions{}, t, c.model);
  ASSERT_EQ(r.findings.size(), 4u);
  std::map<ArtefactKind, const ArtefactFinding*> by_kind;
  for (const ArtefactFinding& f : r.findings) by_kind[f.kind] = &f;
  ASSERT_EQ(by_kind.size(), 4u);
  const ArtefactFinding& swap = *by_kind[ArtefactKind::kSwap];
  EXPECT_EQ(swap.markers, (std::vector<int>{1, 11}));
  EXPECT_EQ(swap.first_frame, 300);
  EXPECT_EQ(swap.last_frame, 349);
  EXPECT_FALSE(swap.evidence.empty());
  const ArtefactFinding& jump = *by_kind[ArtefactKind::kJump];
  EXPECT_EQ(jump.markers, std::vector<int>{6});
  EXPECT_EQ(jump.first_frame, 500);
  EXPECT_EQ(jump.last_frame, 599);
  EXPECT_EQ(jump.group, c.truth.marker_segment[6]);
  EXPECT_EQ(jump.mates, 4);
  // The distances to its mates change by at most the displacement.
  EXPECT_GT(jump.max_deviation_mm, 20.0);
  EXPECT_LE(jump.max_deviation_mm, 80.0 + 3.0);
  const ArtefactFinding& slide = *by_kind[ArtefactKind::kSlide];
  EXPECT_EQ(slide.markers, std::vector<int>{13});
  EXPECT_GT(slide.first_frame, 600);  // found once it is beyond 5 mm
  EXPECT_LT(slide.first_frame, 660);
  EXPECT_EQ(slide.last_frame, 999);
  const ArtefactFinding& spike = *by_kind[ArtefactKind::kSpike];
  EXPECT_EQ(spike.markers, std::vector<int>{2});
  EXPECT_EQ(spike.first_frame, 700);
  EXPECT_EQ(spike.last_frame, 701);
}

// Three mates: the distances judge, the median over mates keeps a swap to its two markers.
TEST(ArtefactCheck, ASwapWithThreeMatesEachIsFoundByDistances) {
  Chain c = MakeChain(4);
  Swap(&c.cap.points, 1, 9, 300, 349);
  const ArtefactCheckResult r = CheckArtefacts(ArtefactCheckOptions{}, c.cap.points, c.model);
  ASSERT_EQ(r.findings.size(), 1u);
  EXPECT_EQ(r.findings[0].kind, ArtefactKind::kSwap);
  EXPECT_EQ(r.findings[0].markers, (std::vector<int>{1, 9}));
  EXPECT_EQ(r.findings[0].first_frame, 300);
  EXPECT_EQ(r.findings[0].last_frame, 349);
}

// A marker of a two-marker segment cannot be told from its mate by their distance: both are
// named, the one whose path kinks first.
TEST(ArtefactCheck, APairNamesBothMarkersTheMovedOneFirst) {
  Chain c = MakeChain(2);
  Displace(&c.cap.points, 2, 400, 479, Eigen::Vector3d(0, 0, 70));
  const ArtefactCheckResult r = CheckArtefacts(ArtefactCheckOptions{}, c.cap.points, c.model);
  ASSERT_EQ(r.findings.size(), 1u);
  EXPECT_EQ(r.findings[0].kind, ArtefactKind::kJump);
  EXPECT_EQ(r.findings[0].markers, (std::vector<int>{2, 3}));
  EXPECT_EQ(r.findings[0].mates, 1);
  EXPECT_NE(r.findings[0].evidence.find("pair"), std::string::npos);
}

// A spike on a marker with soft-tissue-like slow motion over its segment (two mates, judged by
// distances): the local test finds it although the usual spread of its distances is wide.
TEST(ArtefactCheck, LocalTestFindsASpikeOverSlowDeformation) {
  Chain c = MakeChain(3);
  Trajectories& t = c.cap.points;
  for (int f = 0; f < t.NumFrames(); ++f) {  // marker 4 wobbles 15 mm at 0.5 Hz over its segment
    Displace(&t, 4, f, f, Eigen::Vector3d(15.0 * std::sin(2 * M_PI * 0.5 * f / 100.0), 0, 0));
  }
  Displace(&t, 4, 650, 650, Eigen::Vector3d(0, 0, 25));
  const ArtefactCheckResult r = CheckArtefacts(ArtefactCheckOptions{}, t, c.model);
  ASSERT_EQ(r.findings.size(), 1u) << r.findings[0].evidence;
  EXPECT_EQ(r.findings[0].kind, ArtefactKind::kSpike);
  EXPECT_EQ(r.findings[0].markers, std::vector<int>{4});
  EXPECT_EQ(r.findings[0].first_frame, 650);
  EXPECT_EQ(r.findings[0].last_frame, 650);
  EXPECT_NE(r.findings[0].evidence.find("local"), std::string::npos);
}

TEST(ArtefactCheck, MarkersWithoutMatesAreUnchecked) {
  Chain c = MakeChain(4);
  FbmModel model = c.model;
  // Marker 0 alone in a group of its own, marker 1 in none.
  auto& g0 = model.groups[0].markers;
  g0.erase(std::remove(g0.begin(), g0.end(), 0), g0.end());
  g0.erase(std::remove(g0.begin(), g0.end(), 1), g0.end());
  FbmGroup alone;
  alone.id = static_cast<int>(model.groups.size());
  alone.markers = {0};
  model.groups.push_back(alone);
  model.unassigned = {1};
  const ArtefactCheckResult r = CheckArtefacts(ArtefactCheckOptions{}, c.cap.points, model);
  EXPECT_EQ(r.unchecked, (std::vector<int>{0, 1}));
  EXPECT_EQ(r.checked_markers, 10);
}

TEST(ArtefactCheck, JsonHasTheDocumentedFields) {
  Chain c = MakeChain(4);
  Displace(&c.cap.points, 5, 500, 599, Eigen::Vector3d(80, 0, 0));
  const ArtefactCheckOptions o;
  const nlohmann::json js = ArtefactCheckToJson(CheckArtefacts(o, c.cap.points, c.model), c.model, o, 1, 100.0);
  EXPECT_EQ(js["schema"], "fbm-check");
  EXPECT_EQ(js["counts"]["jump"], 1);
  ASSERT_EQ(js["findings"].size(), 1u);
  const auto& f = js["findings"][0];
  for (const char* key : {"kind", "markers", "group", "first_frame", "last_frame", "first_frame_number", "last_frame_number",
                          "start_s", "duration_s", "max_deviation_mm", "median_deviation_mm", "max_z", "mates", "evidence"}) {
    EXPECT_TRUE(f.contains(key)) << key;
  }
  EXPECT_EQ(f["markers"][0], c.cap.labels[5]);
  EXPECT_EQ(f["first_frame_number"], 501);
  EXPECT_DOUBLE_EQ(f["duration_s"].get<double>(), 1.0);
}

TEST(ArtefactCheck, BadOptionsAndAMismatchedModelAreRefused) {
  const Chain c = MakeChain(3);
  ArtefactCheckOptions o;
  o.z_limit = 0.0;
  EXPECT_THROW(CheckArtefacts(o, c.cap.points, c.model), Error);
  FbmModel fewer = c.model;
  fewer.markers.pop_back();
  EXPECT_THROW(CheckArtefacts(ArtefactCheckOptions{}, c.cap.points, fewer), Error);
}

}  // namespace
}  // namespace fbm
