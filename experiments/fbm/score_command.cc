// fbm score model.json truth.json: an inferred FBM against the truth.
#include <cstdio>
#include <iostream>

#include "experiments/fbm/commands.h"
#include "fbm/core/error.h"
#include "fbm/io/file.h"
#include "fbm/io/internal/json_text.h"
#include "fbm/io/label_map.h"
#include "fbm/io/model_io.h"
#include "fbm/io/truth_io.h"
#include "fbm/structure/score.h"

namespace fbm::cli {

std::string ScoreReport(const StructureScore& s, const FbmModel& m, const ReferenceStructure& t) {
  char buf[512];
  std::string out;
  std::snprintf(buf, sizeof buf,
                "markers scored   %d (only in the model %d, only in the truth %d)\n"
                "partition        ARI %.3f   NMI %.3f   VI %.3f nats\n"
                "groups           %d for %d segments\n"
                "parent links     %d of %d correct (rooted accuracy %.3f); root %s\n"
                "undirected edges precision %.3f  recall %.3f  F1 %.3f  (%d of %d predicted, %d true)\n",
                s.markers_scored, s.markers_only_in_model, s.markers_only_in_truth, s.partition.adjusted_rand_index,
                s.partition.normalized_mutual_information, s.partition.variation_of_information, s.num_groups,
                s.num_segments, s.links_correct, s.links, s.rooted_accuracy, s.root_correct ? "correct" : "wrong",
                s.edge_precision, s.edge_recall, s.edge_f1, s.edges_matched, s.edges_predicted, s.edges_true);
  out += buf;
  out += "\ngroup  segment          purity  parent\n";
  for (std::size_t g = 0; g < s.group_segment.size(); ++g) {
    const std::string seg = s.group_segment[g] < 0 ? "-" : t.segment_names[s.group_segment[g]];
    const int p = m.groups[g].parent;
    std::snprintf(buf, sizeof buf, "G%-5zu %-16s %6.2f  %s\n", g, seg.c_str(), s.group_purity[g],
                  p < 0 ? "root" : ("G" + std::to_string(p)).c_str());
    out += buf;
  }
  std::string split;
  for (std::size_t seg = 0; seg < s.segment_group_count.size(); ++seg) {
    if (s.segment_group_count[seg] > 1) split += " " + t.segment_names[seg] + "(" + std::to_string(s.segment_group_count[seg]) + ")";
  }
  if (!split.empty()) out += "segments split over several groups:" + split + "\n";
  return out;
}

void AddScoreCommand(CLI::App& app) {
  struct Args {
    std::string model, truth;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("score", "score an inferred model.json against a truth.json");
  cmd->add_option("MODEL", a->model, "model.json from fbm infer")->required();
  cmd->add_option("TRUTH", a->truth, "truth.json from fbm synth, or a label map (fbm-label-map) for a labelled recording")
      ->required();
  cmd->add_flag("--json", a->json, "print JSON instead of a table");
  cmd->callback([a] {
    const FbmModel m = ReadModelJson(a->model);
    // TRUTH is a truth.json, or a label map (schema fbm-label-map) applied to the model's labels.
    const MappedFile file(a->truth);
    const nlohmann::json j = internal::ParseJsonText(file.text(), a->truth);
    const ReferenceStructure t = IsLabelMap(j) ? ReferenceFromLabelMap(j, m.markers, a->truth) : ReferenceFromTruthJson(j, a->truth);
    const StructureScore s = ScoreStructure(m, t);
    if (a->json) {
      std::cout << s.ToJson(m, t).dump(2) << "\n";
    } else {
      std::cout << ScoreReport(s, m, t);
    }
  });
}

}  // namespace fbm::cli
