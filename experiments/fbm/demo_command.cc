// fbm demo: the README's first command. Synthesizes a human range-of-motion capture with
// realistic artefacts, infers its FBM as `fbm infer` does by default (--method auto), scores it
// against the truth, fits the joint centres of the inferred groups (fbm joints) and writes the
// capture, the model, the joints, the DOT tree, the 3-D page of fbm view and a short report into
// one folder; the paper's method (s = 1) on the same capture is scored beside it.
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "experiments/fbm/commands.h"
#include "experiments/fbm/view_assets.h"
#include "experiments/fbm/view_page.h"
#include "fbm/core/error.h"
#include "fbm/io/capture_io.h"
#include "fbm/io/file.h"
#include "fbm/io/model_io.h"
#include "fbm/joints/model_joints.h"
#include "fbm/structure/pipeline.h"
#include "fbm/structure/score.h"
#include "fbm/synth/synthesize.h"

namespace fbm::cli {

void AddDemoCommand(CLI::App& app) {
  struct Args {
    std::string out_dir = "fbm-demo";
    synth::SynthOptions o;
    std::string motion = "rom";
  };
  auto a = std::make_shared<Args>();
  // Realistic defaults: 60 s of ROM at 100 Hz, 0.5 mm noise, 5 mm breathing, 10 mm/rad STA
  // with 2 mm wobble, 2 % occlusion in gaps of 20 frames.
  a->o.motion.seconds = 60;
  a->o.artefacts = synth::DemoArtefacts();
  a->o.seed = 7;
  CLI::App* cmd = app.add_subcommand("demo", "synthesize a human ROM, infer its FBM, score it against the truth");
  cmd->add_option("-o,--out", a->out_dir, "folder to write into")->capture_default_str();
  AddSynthOptions(cmd, &a->o, &a->motion);
  cmd->callback([a] {
    const auto start = std::chrono::steady_clock::now();
    ApplyMotion(a->motion, &a->o);
    const synth::SynthResult sr = synth::Synthesize(a->o);
    const std::string name = sr.capture.source.path;
    const auto files = synth::WriteSynthOutput(sr, a->out_dir, name);
    const Capture cap = ReadCapture(files[0]);  // what a user's file would give
    FbmOptions auto_options;
    auto_options.method = FbmMethod::kAuto;
    const FbmResult r = InferFbm(auto_options, cap);
    const std::string model = a->out_dir + "/model.json", dot = a->out_dir + "/tree.dot";
    WriteModelJson(r.model, model);
    WriteFileAtomically(dot, ModelToDot(r.model));
    const ModelJointsOptions jo;
    const ModelJoints joints = FitModelJoints(jo, cap.points, r.model);
    const std::string joints_file = a->out_dir + "/joints.json";
    WriteFileAtomically(joints_file, ModelJointsToJson(joints, r.model, jo).dump(2) + "\n");
    int usable = 0, links = 0;
    for (const GroupLink& l : joints.links) {
      if (l.parent < 0) continue;
      ++links;
      usable += l.joint.IsUsable();
    }
    const std::string joints_text = "joint centres     " + std::to_string(usable) + " of " + std::to_string(links) +
                                    " links usable; " + std::to_string(joints.flagged_groups.size()) +
                                    " parent links flagged by joint residual (" + joints_file + ")\n";
    const ReferenceStructure truth = sr.truth.structure;
    // The page of fbm view: the capture in 3-D with auto's groups, joints and the truth.
    std::string view_text;
    if (EmbeddedViewAssets().HasThree()) {
      const nlohmann::json joints_json = ModelJointsToJson(joints, r.model, jo);
      ViewInput vi;
      vi.capture = &cap;
      vi.capture_name = files[0];
      vi.model = &r.model;
      vi.model_name = model;
      vi.joints = &joints_json;
      vi.joints_name = joints_file;
      vi.truth = &truth;
      const ViewPage page = BuildViewPage(vi);
      WriteFileAtomically(a->out_dir + "/view.html", page.html);
      view_text = "3-D view          " + a->out_dir + "/view.html (open it in a browser; red halos: " +
                  std::to_string(page.flagged) + " markers whose group disagrees with the truth)\n";
    } else {
      view_text = "3-D view          not written: this build has no three.js (./fbm.sh build installs it)\n";
    }
    const StructureScore score = ScoreStructure(r.model, truth);
    const std::string report_text = ScoreReport(score, r.model, truth);
    // The paper's method (s = 1) on the same capture, scored side by side.
    const FbmResult rp = InferFbm(FbmOptions{}, cap);
    const std::string model_paper = a->out_dir + "/model_paper.json";
    WriteModelJson(rp.model, model_paper);
    const StructureScore sp = ScoreStructure(rp.model, truth);
    char side[512];
    std::snprintf(side, sizeof side,
                  "methods side by side   auto    paper (s = 1)\n"
                  "  ARI                  %.3f   %.3f\n"
                  "  groups               %-5d   %d (for %d segments)\n"
                  "  rooted accuracy      %.3f   %.3f\n"
                  "  edge F1              %.3f   %.3f\n",
                  score.partition.adjusted_rand_index, sp.partition.adjusted_rand_index, score.num_groups, sp.num_groups,
                  score.num_segments, score.rooted_accuracy, sp.rooted_accuracy, score.edge_f1, sp.edge_f1);
    const std::string side_text = std::string(side) + "  (the paper's model: " + model_paper + ")\n";
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::string report = "# fbm demo\n\n";
    report += "Capture: `" + files[0] + "` (" + a->o.body + ", " + a->motion + ", " + std::to_string(cap.NumMarkers()) +
              " markers, " + std::to_string(cap.NumFrames()) + " frames at " + std::to_string(static_cast<int>(cap.rate_hz)) +
              " Hz), synthesized with `" + sr.truth.parameters.dump() + "`.\n\n";
    report += "FBM inferred with `--method auto` (the default of `fbm infer`); model `" + model + "`, tree `" + dot +
              "`. The paper's method (`--method paper`, s = 1) on the same capture: `" + model_paper + "`.\n\n";
    report += "```\n" + report_text + joints_text + view_text + "```\n\n```\n" + side_text + "```\n";
    WriteFileAtomically(a->out_dir + "/report.md", report);
    PrintModelSummary(r.model);
    std::printf("\nscore against the truth (%s/truth.json):\n%s%s%s\n%s\nwrote %s, model.json, model_paper.json, joints.json, tree.dot, view.html, report.md in %s (%.1f s)\n",
                a->out_dir.c_str(), report_text.c_str(), joints_text.c_str(), view_text.c_str(), side_text.c_str(), files[0].c_str(),
                a->out_dir.c_str(), seconds);
  });
}

}  // namespace fbm::cli
