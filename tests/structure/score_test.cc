#include "fbm/structure/score.h"

#include <gtest/gtest.h>

namespace fbm {
namespace {

// Truth: a chain A (root) - B - C with two markers each.
ReferenceStructure Truth() {
  ReferenceStructure t;
  t.marker_labels = {"a1", "a2", "b1", "b2", "c1", "c2"};
  t.marker_segment = {0, 0, 1, 1, 2, 2};
  t.segment_names = {"A", "B", "C"};
  t.segment_parent = {-1, 0, 1};
  t.root_segment = 0;
  return t;
}

FbmModel Model(const std::vector<std::vector<int>>& groups, const std::vector<int>& parents) {
  FbmModel m;
  m.markers = {"a1", "a2", "b1", "b2", "c1", "c2"};
  for (std::size_t g = 0; g < groups.size(); ++g) {
    m.groups.push_back({static_cast<int>(g), groups[g], groups[g][0], parents[g], {}});
  }
  return m;
}

constexpr double kExact = 1e-12;

TEST(Score, IdenticalStructure) {
  const StructureScore s = ScoreStructure(Model({{0, 1}, {2, 3}, {4, 5}}, {-1, 0, 1}), Truth());
  EXPECT_NEAR(s.partition.adjusted_rand_index, 1.0, kExact);
  EXPECT_EQ(s.links, 2);
  EXPECT_EQ(s.links_correct, 2);
  EXPECT_TRUE(s.root_correct);
  EXPECT_EQ(s.edge_f1, 1.0);
  EXPECT_EQ(s.markers_scored, 6);
}

TEST(Score, OneMarkerMoved) {
  // b2 in C's group: contingency gives index 2, expected 0.8, max 3.5 -> ARI 1.2 / 2.7.
  const StructureScore s = ScoreStructure(Model({{0, 1}, {2}, {3, 4, 5}}, {-1, 0, 1}), Truth());
  EXPECT_NEAR(s.partition.adjusted_rand_index, 1.2 / 2.7, kExact);
  EXPECT_EQ(s.group_segment, (std::vector<int>{0, 1, 2}));
  EXPECT_NEAR(s.group_purity[2], 2.0 / 3.0, kExact);
  EXPECT_EQ(s.links_correct, 2);
  EXPECT_EQ(s.edge_f1, 1.0);
}

TEST(Score, TwoGroupsMerged) {
  // B and C merged, hanging from A: ARI (3 - 1.4) / (5 - 1.4); the merged group maps to B (tie,
  // lower index); one true edge of two found.
  const StructureScore s = ScoreStructure(Model({{0, 1}, {2, 3, 4, 5}}, {-1, 0}), Truth());
  EXPECT_NEAR(s.partition.adjusted_rand_index, 1.6 / 3.6, kExact);
  EXPECT_EQ(s.group_segment[1], 1);
  EXPECT_EQ(s.links_correct, 1);
  EXPECT_EQ(s.edge_precision, 1.0);
  EXPECT_EQ(s.edge_recall, 0.5);
  EXPECT_NEAR(s.edge_f1, 2.0 / 3.0, kExact);
}

TEST(Score, WrongParent) {
  const StructureScore s = ScoreStructure(Model({{0, 1}, {2, 3}, {4, 5}}, {-1, 0, 0}), Truth());
  EXPECT_NEAR(s.partition.adjusted_rand_index, 1.0, kExact);
  EXPECT_EQ(s.links_correct, 1);
  EXPECT_EQ(s.rooted_accuracy, 0.5);
  EXPECT_EQ(s.edge_precision, 0.5);
  EXPECT_EQ(s.edge_recall, 0.5);
}

TEST(Score, SplitSegmentLinkedToItselfIsCorrect) {
  const StructureScore s = ScoreStructure(Model({{0, 1}, {2}, {3}, {4, 5}}, {-1, 0, 1, 2}), Truth());
  EXPECT_EQ(s.links, 3);
  EXPECT_EQ(s.links_correct, 3);
  EXPECT_EQ(s.segment_group_count[1], 2);
  EXPECT_EQ(s.edge_f1, 1.0);
}

TEST(Score, GhostsAndUnmatchedMarkersAreLeftOut) {
  ReferenceStructure t = Truth();
  t.marker_labels.push_back("GHOST1");
  t.marker_segment.push_back(-1);
  t.marker_labels.push_back("d1");  // on C, but not in the model
  t.marker_segment.push_back(2);
  FbmModel m = Model({{0, 1}, {2, 3}, {4, 5, 6}}, {-1, 0, 1});
  m.markers.push_back("GHOST1");
  const StructureScore s = ScoreStructure(m, t);
  EXPECT_EQ(s.markers_scored, 6);
  EXPECT_EQ(s.markers_only_in_model, 1);
  EXPECT_EQ(s.markers_only_in_truth, 1);
  EXPECT_NEAR(s.partition.adjusted_rand_index, 1.0, kExact);
}

}  // namespace
}  // namespace fbm
