// fbm check CAPTURE model.json [--json] [-o check.json]: where markers stop riding with their
// group (artefact_check.h): label swaps, jumps, slides, spikes, each with its evidence.
#include <cstdio>

#include "experiments/fbm/commands.h"
#include "fbm/core/error.h"
#include "fbm/io/capture_io.h"
#include "fbm/io/file.h"
#include "fbm/io/model_io.h"
#include "fbm/signal/artefact_check.h"

namespace fbm::cli {

void AddCheckCommand(CLI::App& app) {
  struct Args {
    std::string capture, model, out;
    bool json = false;
    ArtefactCheckOptions check;
    ReadOptions read{.keep_quality = false};  // no capture is written back
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("check", "find label swaps, jumps, slides and spikes from the FBM (markers leaving their group)");
  cmd->add_option("CAPTURE", a->capture, "the capture the model was inferred from (.c3d, .trc, .tsv)")->required();
  cmd->add_option("MODEL", a->model, "model.json from fbm infer")->required();
  cmd->add_flag("--json", a->json, "print the findings as JSON (schema fbm-check) instead of a table");
  cmd->add_option("-o,--output", a->out, "also write the JSON to this file");
  cmd->add_option("--z-limit", a->check.z_limit, "robust sd a marker's distances to its mates must leave their usual values by")
      ->capture_default_str();
  cmd->add_option("--min-deviation", a->check.min_deviation_mm, "... and mm")->capture_default_str();
  cmd->add_option("--spike-frames", a->check.spike_max_frames, "runs up to this many frames are spikes")->capture_default_str();
  cmd->add_option("--merge-frames", a->check.merge_frames, "off runs this close are one")->capture_default_str();
  AddReadOptions(cmd, &a->read);
  cmd->callback([a] {
    CheckOutputPath(a->out, {a->capture, a->model});
    std::string error;
    if (!a->check.IsValid(&error)) throw Error(error);
    const FbmModel model = ReadModelJson(a->model);
    const Capture cap = ReadCapture(a->capture, a->read);
    const Trajectories points = MarkersOfModel(cap, model, a->capture, a->model);
    const ArtefactCheckResult r = CheckArtefacts(a->check, points, model);
    const nlohmann::json js = ArtefactCheckToJson(r, model, a->check, static_cast<int>(cap.first_frame), cap.rate_hz);
    if (!a->out.empty()) WriteFileAtomically(a->out, js.dump(2) + "\n");
    if (a->json) {
      std::printf("%s\n", js.dump(2).c_str());
      return;
    }
    std::printf("kind   frames (file)      seconds          markers                  group  max_mm  median_mm  evidence\n");
    for (const ArtefactFinding& f : r.findings) {
      std::string labels;
      for (int m : f.markers) labels += (labels.empty() ? "" : (f.kind == ArtefactKind::kSwap ? "<->" : "+")) + model.markers[static_cast<std::size_t>(m)];
      const double rate = cap.rate_hz > 0 ? cap.rate_hz : 0.0;
      char seconds[64] = "-";
      if (rate > 0) std::snprintf(seconds, sizeof seconds, "%.2f-%.2f", f.first_frame / rate, (f.last_frame + 1) / rate);
      std::printf("%-6s %7lld-%-10lld %-16s %-24s G%-4d %7.1f %10.1f  %s\n", ArtefactKindName(f.kind),
                  static_cast<long long>(cap.first_frame + f.first_frame), static_cast<long long>(cap.first_frame + f.last_frame),
                  seconds, labels.c_str(), f.group, f.max_deviation_mm, f.median_deviation_mm, f.evidence.c_str());
    }
    int counts[4] = {0, 0, 0, 0};
    for (const ArtefactFinding& f : r.findings) ++counts[static_cast<int>(f.kind)];
    std::printf("%zu finding(s): %d swap, %d jump, %d slide, %d spike; %d markers checked", r.findings.size(), counts[0], counts[1],
                counts[2], counts[3], r.checked_markers);
    if (!r.unchecked.empty()) {
      std::printf("; %zu without a group mate, not checked:", r.unchecked.size());
      for (int m : r.unchecked) std::printf(" %s", model.markers[static_cast<std::size_t>(m)].c_str());
    }
    std::printf("\n");
  });
}

}  // namespace fbm::cli
