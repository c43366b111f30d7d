#pragma once
// Scoring an inferred FBM against the true structure (`fbm score`).
//
// Markers are matched by label. Markers of the truth that lie on no body part (ghosts) and
// markers the other side does not have are left out of every score and counted.
//  - The marker partition: groups against segments, with the adjusted Rand index, NMI and the
//    variation of information (stats/partition_metrics.h).
//  - Each group is mapped to its majority segment (ties: the lower segment index), with its
//    purity (the majority's share of the group).
//  - Parent links: the true tree is the segment tree rooted as FBM roots it (at the head),
//    contracted over segments without scored markers. A non-root group's link to its parent is
//    correct when the parent group's segment is the true parent of the group's segment, or the
//    same segment (a split segment linked to itself). Rooted accuracy = correct / links.
//  - Undirected edges: the set of {segment(group), segment(parent)} pairs between different
//    segments against the true edges: precision, recall and F1.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fbm/core/fbm_model.h"
#include "fbm/core/reference_structure.h"
#include "fbm/stats/partition_metrics.h"

namespace fbm {

struct StructureScore {
  int markers_scored = 0;
  int markers_only_in_model = 0;  // including markers the truth puts on no segment
  int markers_only_in_truth = 0;
  int markers_unassigned = 0;     // body markers the model leaves unassigned: scored as singletons
  PartitionAgreement partition;
  int num_groups = 0;
  int num_segments = 0;  // segments with scored markers
  std::vector<int> group_segment;   // per model group: majority segment, -1 if no scored marker
  std::vector<double> group_purity;
  std::vector<int> segment_group_count;  // per truth segment: groups mapped to it
  int links = 0;
  int links_correct = 0;
  double rooted_accuracy = 0.0;
  bool root_correct = false;
  int edges_true = 0, edges_predicted = 0, edges_matched = 0;
  double edge_precision = 0.0, edge_recall = 0.0, edge_f1 = 0.0;

  nlohmann::json ToJson(const FbmModel& model, const ReferenceStructure& truth) const;
};

StructureScore ScoreStructure(const FbmModel& model, const ReferenceStructure& truth);

}  // namespace fbm
