#pragma once
// The subcommands of the fbm command line. Each Add*Command registers its options and callback;
// a callback throws fbm::Error for bad input, which main() turns into one line and exit code 2.

#include <CLI/CLI.hpp>

#include "fbm/core/capture.h"
#include "fbm/core/fbm_model.h"
#include "fbm/io/read_options.h"
#include "fbm/structure/score.h"
#include "fbm/synth/synthesize.h"

namespace fbm::cli {

// --keep-non-markers, --strip-subject, --keep-zeros.
void AddReadOptions(CLI::App* app, ReadOptions* options);

// The readable summary of `fbm infer`: thresholds, then one line per group.
void PrintModelSummary(const FbmModel& model);

// The capture's markers in the model's order (a model inferred with --drop-unseen lists fewer);
// fbm::Error naming `file` when one is missing.
Trajectories MarkersOfModel(const Capture& cap, const FbmModel& model, const std::string& file, const std::string& model_file);

// The options of a synthetic capture (fbm synth and fbm demo), and their check.
void AddSynthOptions(CLI::App* cmd, synth::SynthOptions* options, std::string* motion);
void ApplyMotion(const std::string& motion, synth::SynthOptions* options);

// The readable report of `fbm score`.
std::string ScoreReport(const StructureScore& score, const FbmModel& model, const ReferenceStructure& truth);

void AddInfoCommand(CLI::App& app);
void AddSynthCommand(CLI::App& app);
void AddScoreCommand(CLI::App& app);
void AddGmmCommand(CLI::App& app);
void AddConvertCommand(CLI::App& app);
void AddDemoCommand(CLI::App& app);
void AddInferCommand(CLI::App& app);
void AddJointsCommand(CLI::App& app);
void AddSweepCommand(CLI::App& app);
void AddViewCommand(CLI::App& app);
void AddFillCommand(CLI::App& app);
void AddCheckCommand(CLI::App& app);

}  // namespace fbm::cli
