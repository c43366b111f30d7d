#include "fbm/structure/score.h"

#include <algorithm>
#include <map>
#include <set>

namespace fbm {

StructureScore ScoreStructure(const FbmModel& model, const ReferenceStructure& truth) {
  StructureScore r;
  const int ns = static_cast<int>(truth.segment_names.size());
  // Marker matching by label.
  std::vector<int> model_group_of(model.markers.size(), -1);
  for (const auto& g : model.groups) {
    for (int m : g.markers) model_group_of[m] = g.id;
  }
  std::vector<int> part_model, part_truth;
  // A marker of a real segment that the model leaves unassigned counts as a group of its own
  // (labels after the model's groups), so leaving hard markers out never raises the score.
  int next_singleton = static_cast<int>(model.groups.size());
  std::vector<std::map<int, int>> counts(model.groups.size());  // group -> segment -> markers
  std::set<std::string> model_labels(model.markers.begin(), model.markers.end());
  for (std::size_t m = 0; m < model.markers.size(); ++m) {
    const int t = truth.FindMarker(model.markers[m]);
    if (t >= 0 && truth.marker_segment[t] >= 0 && model_group_of[m] < 0) {
      part_model.push_back(next_singleton++);
      part_truth.push_back(truth.marker_segment[t]);
      ++r.markers_unassigned;
      continue;
    }
    if (t < 0 || truth.marker_segment[t] < 0 || model_group_of[m] < 0) {
      ++r.markers_only_in_model;
      continue;
    }
    part_model.push_back(model_group_of[m]);
    part_truth.push_back(truth.marker_segment[t]);
    ++counts[model_group_of[m]][truth.marker_segment[t]];
  }
  for (std::size_t t = 0; t < truth.marker_labels.size(); ++t) {
    if (truth.marker_segment[t] >= 0 && model_labels.count(truth.marker_labels[t]) == 0) ++r.markers_only_in_truth;
  }
  r.markers_scored = static_cast<int>(part_model.size());
  r.partition = ComparePartitions(part_model, part_truth);
  r.num_groups = static_cast<int>(model.groups.size());

  // Majority segments.
  r.group_segment.assign(model.groups.size(), -1);
  r.group_purity.assign(model.groups.size(), 0.0);
  r.segment_group_count.assign(ns, 0);
  for (std::size_t g = 0; g < model.groups.size(); ++g) {
    int best = -1, best_count = 0, total = 0;
    for (const auto& [s, c] : counts[g]) {  // ascending segment index: ties keep the lower
      total += c;
      if (c > best_count) best = s, best_count = c;
    }
    r.group_segment[g] = best;
    r.group_purity[g] = total > 0 ? static_cast<double>(best_count) / total : 0.0;
    if (best >= 0) ++r.segment_group_count[best];
  }

  // The true tree contracted over segments without scored markers.
  std::vector<char> has(ns, 0);
  for (int s : part_truth) has[s] = 1;
  for (int s = 0; s < ns; ++s) r.num_segments += has[s];
  std::vector<int> parent(ns, -1);
  for (int s = 0; s < ns; ++s) {
    int p = truth.segment_parent[s];
    while (p >= 0 && !has[p]) p = truth.segment_parent[p];
    parent[s] = p;
  }
  int root = truth.root_segment;
  while (root >= 0 && !has[root]) root = -1;  // a marker-less root: none to find
  std::set<std::pair<int, int>> true_edges, predicted;
  for (int s = 0; s < ns; ++s) {
    if (has[s] && parent[s] >= 0) true_edges.insert({std::min(s, parent[s]), std::max(s, parent[s])});
  }
  for (const auto& g : model.groups) {
    const int sg = r.group_segment[g.id];
    if (g.parent < 0) {
      r.root_correct = sg >= 0 && (sg == root || (root < 0 && parent[sg] < 0));
      continue;
    }
    const int sp = r.group_segment[g.parent];
    if (sg < 0 || sp < 0) continue;
    ++r.links;
    if (sp == parent[sg] || sp == sg) ++r.links_correct;
    if (sp != sg) predicted.insert({std::min(sg, sp), std::max(sg, sp)});
  }
  r.rooted_accuracy = r.links > 0 ? static_cast<double>(r.links_correct) / r.links : 1.0;
  r.edges_true = static_cast<int>(true_edges.size());
  r.edges_predicted = static_cast<int>(predicted.size());
  for (const auto& e : predicted) r.edges_matched += static_cast<int>(true_edges.count(e));
  r.edge_precision = r.edges_predicted > 0 ? static_cast<double>(r.edges_matched) / r.edges_predicted : (r.edges_true == 0 ? 1.0 : 0.0);
  r.edge_recall = r.edges_true > 0 ? static_cast<double>(r.edges_matched) / r.edges_true : 1.0;
  const double pr = r.edge_precision + r.edge_recall;
  r.edge_f1 = pr > 0 ? 2 * r.edge_precision * r.edge_recall / pr : 0.0;
  return r;
}

nlohmann::json StructureScore::ToJson(const FbmModel& model, const ReferenceStructure& truth) const {
  nlohmann::json groups = nlohmann::json::array();
  for (std::size_t g = 0; g < group_segment.size(); ++g) {
    groups.push_back({{"id", g},
                      {"segment", group_segment[g] < 0 ? nlohmann::json(nullptr) : nlohmann::json(truth.segment_names[group_segment[g]])},
                      {"purity", group_purity[g]},
                      {"parent", model.groups[g].parent < 0 ? nlohmann::json(nullptr) : nlohmann::json(model.groups[g].parent)}});
  }
  nlohmann::json segments = nlohmann::json::object();
  for (std::size_t s = 0; s < segment_group_count.size(); ++s) segments[truth.segment_names[s]] = segment_group_count[s];
  return {{"markers_scored", markers_scored},
          {"markers_only_in_model", markers_only_in_model},
          {"markers_only_in_truth", markers_only_in_truth},
          {"markers_unassigned", markers_unassigned},
          {"adjusted_rand_index", partition.adjusted_rand_index},
          {"normalized_mutual_information", partition.normalized_mutual_information},
          {"variation_of_information_nats", partition.variation_of_information},
          {"groups", num_groups},
          {"segments", num_segments},
          {"links", links},
          {"links_correct", links_correct},
          {"rooted_accuracy", rooted_accuracy},
          {"root_correct", root_correct},
          {"edges", {{"true", edges_true}, {"predicted", edges_predicted}, {"matched", edges_matched},
                     {"precision", edge_precision}, {"recall", edge_recall}, {"f1", edge_f1}}},
          {"group_segments", groups},
          {"groups_per_segment", segments}};
}

}  // namespace fbm
