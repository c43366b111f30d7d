// fbm view CAPTURE model.json [--joints joints.json] [--truth truth.json] -o view.html: the FBM
// in 3-D, one self-contained page (view_page.h).
#include <cstdio>

#include "experiments/fbm/commands.h"
#include "experiments/fbm/view_assets.h"
#include "experiments/fbm/view_page.h"
#include "fbm/core/error.h"
#include "fbm/io/capture_io.h"
#include "fbm/io/file.h"
#include "fbm/io/internal/json_text.h"
#include "fbm/io/model_io.h"
#include "fbm/io/truth_io.h"

namespace fbm::cli {

void AddViewCommand(CLI::App& app) {
  struct Args {
    std::string capture, model, joints, truth, out;
    int step = 0;
    ReadOptions read{.keep_quality = false};  // no capture is written back
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("view", "write a self-contained HTML page that shows the FBM in 3-D");
  cmd->add_option("CAPTURE", a->capture, "the capture the model was inferred from (.c3d, .trc, .tsv)")->required();
  cmd->add_option("MODEL", a->model, "model.json from fbm infer")->required();
  cmd->add_option("--joints", a->joints, "joints.json from fbm joints -o: joint centres, flagged links");
  cmd->add_option("--truth", a->truth, "truth.json: colour by true segment, flag markers whose group disagrees");
  cmd->add_option("-o,--output", a->out, "the page to write (.html)")->required();
  cmd->add_option("--step", a->step, "put every N-th frame into the page (0: the smallest step that keeps it under 3 million marker-frames)")
      ->capture_default_str();
  AddReadOptions(cmd, &a->read);
  cmd->callback([a] {
    if (!EmbeddedViewAssets().HasThree()) {
      throw Error("fbm view: this build has no three.js (./fbm.sh build installs it with npm into experiments/fbm/view)");
    }
    CheckOutputPath(a->out, {a->capture, a->model, a->joints, a->truth});
    const FbmModel model = ReadModelJson(a->model);
    const Capture cap = ReadCapture(a->capture, a->read);
    nlohmann::json joints;
    if (!a->joints.empty()) {
      const std::vector<std::uint8_t> bytes = ReadFileBytes(a->joints);
      joints = internal::ParseJsonText(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()), a->joints);
    }
    ReferenceStructure truth;
    if (!a->truth.empty()) truth = ReadTruthStructure(a->truth);
    ViewInput in;
    in.capture = &cap;
    in.capture_name = a->capture;
    in.model = &model;
    in.model_name = a->model;
    in.joints = a->joints.empty() ? nullptr : &joints;
    in.joints_name = a->joints;
    in.truth = a->truth.empty() ? nullptr : &truth;
    in.step = a->step;
    const ViewPage page = BuildViewPage(in);
    WriteFileAtomically(a->out, page.html);
    std::printf("wrote %s: %d markers, %zu groups, %d frames", a->out.c_str(), static_cast<int>(model.markers.size()), model.groups.size(), page.frames);
    if (page.step > 1) std::printf(" (every %d-th)", page.step);
    if (page.joints > 0) std::printf(", %d of %d joint centres", page.joint_tracks, page.joints);
    if (!a->truth.empty()) std::printf(", %d markers disagree with the truth", page.flagged);
    std::printf(", %.1f MB\n", static_cast<double>(page.html.size()) / 1e6);
  });
}

}  // namespace fbm::cli
