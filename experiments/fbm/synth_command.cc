// fbm synth: a synthetic capture with ground truth.
#include <cstdio>
#include <map>
#include <string>

#include "experiments/fbm/commands.h"
#include "fbm/core/error.h"
#include "fbm/io/file.h"
#include "fbm/synth/synthesize.h"

namespace fbm::cli {

void AddSynthOptions(CLI::App* cmd, synth::SynthOptions* o, std::string* motion) {
  // First, so that the options after it change the preset (CLI11 applies options in the order
  // they are declared).
  cmd->add_option_function<std::string>(
         "--artefacts",
         [o](const std::string& preset) { o->artefacts = preset == "demo" ? synth::DemoArtefacts() : synth::ArtefactOptions{}; },
         "start from no artefacts (none) or those of fbm demo (demo: 0.5 mm noise, 5 mm breathing, 10 mm/rad STA with "
         "2 mm wobble, 2 % occlusion); the artefact options below change it")
      ->check(CLI::IsMember({"none", "demo"}));
  cmd->add_option("--body", o->body, "human, human-dense, dog, chain, or a body JSON file")->capture_default_str();
  cmd->add_option("--motion", *motion, "rom, gait or static")->capture_default_str();
  cmd->add_option("--seconds", o->motion.seconds, "duration (s)")->capture_default_str();
  cmd->add_option("--rate", o->motion.rate_hz, "frame rate (Hz)")->capture_default_str();
  cmd->add_option("--amplitude", o->motion.amplitude_scale, "joint excursion scale in (0, 1] (a poor ROM: 0.2)")
      ->capture_default_str();
  static const std::map<std::string, synth::Posture> postures = {
      {"upright", synth::Posture::kUpright}, {"supine", synth::Posture::kSupine}, {"side", synth::Posture::kSide}};
  cmd->add_option("--posture", o->motion.posture, "upright, supine (lying on the back) or side (lying on the left side)")
      ->transform(CLI::CheckedTransformer(postures))
      ->default_str("upright");
  cmd->add_flag("--no-floor-contact{false}", o->motion.floor_contact,
                "keep the root's height instead of resting the lowest marker on the floor z = 0");
  cmd->add_option("--floor-clearance", o->motion.floor_clearance_mm, "height of the lowest marker's centre (mm)")
      ->capture_default_str();
  cmd->add_option("--noise", o->artefacts.noise_mm, "measurement noise sigma (mm)")->capture_default_str();
  cmd->add_option("--noise-correlation", o->artefacts.noise_correlation_s, "AR(1) time constant of the noise (s); 0: white")
      ->capture_default_str();
  cmd->add_option("--breathing", o->artefacts.breathing_mm, "chest-wall breathing amplitude (mm)")->capture_default_str();
  cmd->add_option("--breathing-rate", o->artefacts.breathing_hz, "breathing rate (Hz)")->capture_default_str();
  cmd->add_option("--sta", o->artefacts.sta_mm_per_rad, "soft-tissue artefact (mm per rad of the proximal joint)")
      ->capture_default_str();
  cmd->add_option("--sta-wobble", o->artefacts.sta_wobble_mm, "soft-tissue wobble amplitude (mm)")->capture_default_str();
  cmd->add_option("--occlusion", o->artefacts.occluded_fraction, "occluded fraction of samples")->capture_default_str();
  cmd->add_option("--gap-frames", o->artefacts.mean_gap_frames, "mean gap length (frames)")->capture_default_str();
  cmd->add_option("--dropout", o->artefacts.dropout_markers, "markers lost for the whole capture")->capture_default_str();
  cmd->add_option("--swaps", o->artefacts.swaps, "label swap events")->capture_default_str();
  cmd->add_option("--ghosts", o->artefacts.ghosts, "ghost markers")->capture_default_str();
  cmd->add_option("--chain-segments", o->chain_segments, "segments of the chain body")->capture_default_str();
  cmd->add_option("--chain-markers", o->chain_markers, "markers per segment of the chain body")->capture_default_str();
  cmd->add_flag("--no-anthropometry{false}", o->perturb_anthropometry, "use the body's nominal lengths and offsets");
  cmd->add_option("--seed", o->seed, "random seed")->capture_default_str();
}

void ApplyMotion(const std::string& motion, synth::SynthOptions* o) {
  const auto m = synth::ParseMotion(motion);
  if (!m) throw Error("--motion: expected rom, gait or static, got '" + motion + "'");
  o->motion.type = *m;
  std::string error;
  if (!o->IsValid(&error)) throw Error(error);
}

void AddSynthCommand(CLI::App& app) {
  struct Args {
    synth::SynthOptions o;
    std::string motion = "rom", out, name, write_body;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("synth", "synthesize a capture with ground truth");
  AddSynthOptions(cmd, &a->o, &a->motion);
  cmd->add_option("-o,--out", a->out, "output folder")->required();
  cmd->add_option("--name", a->name, "file name of the capture (default <body>_<motion>)");
  cmd->add_option("--write-body", a->write_body,
                  "also write the body as JSON (the built-in bodies as a start for a body file of your own)");
  cmd->callback([a] {
    ApplyMotion(a->motion, &a->o);
    const synth::SynthResult r = synth::Synthesize(a->o);
    const std::string name = a->name.empty() ? r.capture.source.path : a->name;
    const auto files = synth::WriteSynthOutput(r, a->out, name);
    // The nominal body (before the capture's anthropometric perturbation), as --body reads it.
    if (!a->write_body.empty()) WriteFileAtomically(a->write_body, synth::BodyToJson(synth::NominalBody(a->o)).dump(2) + "\n");
    std::printf("wrote %s, %s and %s/truth.json: %d markers, %d segments, %d frames at %g Hz (seed %llu)\n",
                files[0].c_str(), files[1].c_str(), a->out.c_str(), r.capture.NumMarkers(),
                static_cast<int>(r.body.segments.size()), r.capture.NumFrames(), r.capture.rate_hz,
                static_cast<unsigned long long>(a->o.seed));
  });
}

}  // namespace fbm::cli
