// fbm demo: the README's first command. Synthesizes a capture with known structure, writes it,
// reads it back, infers its FBM and compares the groups with the generator's segments.
#include <cstdio>
#include <filesystem>

#include "experiments/fbm/commands.h"
#include "fbm/core/error.h"
#include "fbm/io/capture_io.h"
#include "fbm/io/file.h"
#include "fbm/io/model_io.h"
#include "fbm/structure/pipeline.h"
#include "fbm/synth/rigid_chain.h"

namespace fbm::cli {
namespace {

struct DemoArgs {
  std::string out_dir = "fbm-demo";
  std::uint64_t seed = 7;
};

}  // namespace

void AddDemoCommand(CLI::App& app) {
  auto args = std::make_shared<DemoArgs>();
  CLI::App* cmd = app.add_subcommand("demo", "synthesize a capture with known structure and analyse it");
  cmd->add_option("-o,--out", args->out_dir, "folder to write into")->capture_default_str();
  cmd->add_option("--seed", args->seed, "random seed")->capture_default_str();
  cmd->callback([args] {
    std::error_code ec;
    std::filesystem::create_directories(args->out_dir, ec);
    if (ec) throw Error(args->out_dir + ": cannot create the folder: " + ec.message());
    synth::RigidChainOptions o;
    o.num_segments = 5;
    o.markers_per_segment = 3;
    o.noise_mm = 0.5;
    o.amplitude_deg = 30;
    o.seconds = 30;
    o.seed = args->seed;
    synth::RigidChainTruth truth;
    Capture cap = GenerateRigidChain(o, &truth);
    const std::string c3d = args->out_dir + "/chain.c3d", trc = args->out_dir + "/chain.trc";
    WriteCapture(cap, c3d);
    WriteCapture(cap, trc);
    const Capture back = ReadCapture(c3d);
    std::printf("fbm demo (seed %llu): a rigid chain of %d segments x %d markers, %d frames at %.0f Hz,\n"
                "%.0f-degree joint motion, %.1f mm noise; wrote %s and %s.\n\n",
                static_cast<unsigned long long>(args->seed), o.num_segments, o.markers_per_segment, back.NumFrames(),
                back.rate_hz, o.amplitude_deg, o.noise_mm, c3d.c_str(), trc.c_str());
    const FbmResult r = InferFbm(FbmOptions{}, back);
    const std::string model = args->out_dir + "/model.json", dot = args->out_dir + "/tree.dot";
    WriteModelJson(r.model, model);
    WriteFileAtomically(dot, ModelToDot(r.model));
    PrintModelSummary(r.model);
    // The generator's segments against the groups found: each group should hold one segment.
    int pure = 0;
    for (const auto& g : r.model.groups) {
      bool same = true;
      for (int m : g.markers) same &= truth.marker_segment[m] == truth.marker_segment[g.markers.front()];
      pure += same;
    }
    std::printf("\n%zu groups for %d true segments, %d of them within one segment; wrote %s and %s.\n",
                r.model.groups.size(), o.num_segments, pure, model.c_str(), dot.c_str());
  });
}

}  // namespace fbm::cli
