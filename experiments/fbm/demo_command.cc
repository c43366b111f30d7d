// fbm demo: the README's first command. Synthesizes a capture with known structure, writes it,
// reads it back and shows what it holds.
#include <cstdio>
#include <filesystem>

#include "experiments/fbm/commands.h"
#include "fbm/core/error.h"
#include "fbm/io/capture_io.h"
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
    o.seconds = 30;
    o.seed = args->seed;
    synth::RigidChainTruth truth;
    Capture cap = GenerateRigidChain(o, &truth);
    const std::string c3d = args->out_dir + "/chain.c3d", trc = args->out_dir + "/chain.trc";
    WriteCapture(cap, c3d);
    WriteCapture(cap, trc);
    const Capture back = ReadCapture(c3d);
    std::printf("fbm demo (seed %llu): a rigid chain of %d segments x %d markers, %d frames at %.0f Hz,\n"
                "0.5 mm noise; wrote %s and %s, read back %d markers.\n",
                static_cast<unsigned long long>(args->seed), o.num_segments, o.markers_per_segment,
                back.NumFrames(), back.rate_hz, c3d.c_str(), trc.c_str(), back.NumMarkers());
  });
}

}  // namespace fbm::cli
