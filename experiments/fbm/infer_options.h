#pragma once
// The options of `fbm infer` that choose the method and its settings (everything but the input
// and output files), shared by `fbm infer` and `fbm sweep` (whose axes may be any of them).

#include <cstdint>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "fbm/core/capture.h"
#include "fbm/structure/pipeline.h"

namespace fbm::cli {

struct InferArgs {
  std::optional<double> s, s_distance, s_coherence;
  std::string up = "auto", root, gmm = "bic", gmm_transform = "identity", cosine = "product", quantile = "linear";
  int gmm_kmax = 6;
  double gmm_tolerance = EmOptions{}.tolerance;
  double fj_tolerance = FigueiredoJainOptions{}.tolerance;
  int min_common_frames = 20;
  int gradient_lag = 1;
  int threads = 0;
  double min_motion_mm = 20.0;
  std::uint64_t seed = 1;
  // auto by default; the library's FbmOptions keeps the paper's method as its default.
  std::string method = "auto";
  double auto_soft_tissue_mm = AutoOptions().parts.soft_tissue_mm;
  double auto_frame_percentile = AutoOptions().parts.frame_percentile;
  double auto_soft_tissue_extreme_mm = AutoOptions().parts.soft_tissue_extreme_mm;
  double auto_capture_soft_tissue = AutoOptions().capture_soft_tissue_factor;
  double auto_min_valid = AutoOptions().min_valid_fraction;
  double auto_computed_mm = AutoOptions().computed_max_range_mm;
};


// Registers every option of InferArgs on `cmd` with its help and default.
void AddInferOptions(CLI::App* cmd, InferArgs* args);

// The FbmOptions the arguments name, as far as they do not depend on the capture; throws
// fbm::Error with the option's name for a value it does not know.
FbmOptions InferOptionsFromArgs(const InferArgs& args);

// The options that need the capture (`--up file`, `--root`), then the whole check; throws
// fbm::Error naming `file` where the capture lacks what an option names.
void ApplyCaptureInferOptions(const InferArgs& args, const Capture& capture, const std::string& file, FbmOptions* options);

}  // namespace fbm::cli
