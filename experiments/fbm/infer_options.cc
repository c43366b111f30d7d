#include "experiments/fbm/infer_options.h"

#include "fbm/core/error.h"

namespace fbm::cli {
namespace {

void ParseAutoOptions(const InferArgs& a, FbmOptions* o) {
  if (a.method == "auto") {
    o->method = FbmMethod::kAuto;
  } else if (a.method != "paper") {
    throw Error("--method: expected paper or auto, got '" + a.method + "'");
  }
  AutoOptions& x = o->automatic;
  x.parts.soft_tissue_mm = a.auto_soft_tissue_mm;
  x.parts.frame_percentile = a.auto_frame_percentile;
  x.parts.soft_tissue_extreme_mm = a.auto_soft_tissue_extreme_mm;
  x.capture_soft_tissue_factor = a.auto_capture_soft_tissue;
  x.min_valid_fraction = a.auto_min_valid;
  x.computed_max_range_mm = a.auto_computed_mm;
  x.parts.num_threads = a.threads;
}

}  // namespace

void AddInferOptions(CLI::App* cmd, InferArgs* args) {
  cmd->add_option("--method", args->method, "auto (tuning-free) or paper (the seed paper's method, as published, with its s)")
      ->capture_default_str();
  cmd->add_option("--auto-soft-tissue", args->auto_soft_tissue_mm,
                  "auto: soft tissue, mm per coordinate: how far a skin marker moves against its bone in the frame percentile's frame")
      ->capture_default_str();
  cmd->add_option("--auto-soft-tissue-extreme", args->auto_soft_tissue_extreme_mm,
                  "auto: soft tissue at its extremes, mm: the 99th percentile frame's bound; 0: off")
      ->capture_default_str();
  cmd->add_option("--auto-capture-soft-tissue", args->auto_capture_soft_tissue,
                  "auto: lower the soft tissue to C times the parts' own residual level and find them again; 0: off")
      ->capture_default_str();
  cmd->add_option("--auto-frame-percentile", args->auto_frame_percentile,
                  "auto: the percentile over frames of the extra residual of two parts' union that decides one body or two")
      ->capture_default_str();
  cmd->add_option("--auto-min-valid", args->auto_min_valid, "auto: a lone marker seen in fewer than this share of frames is unassigned")
      ->capture_default_str();
  cmd->add_option("--auto-computed", args->auto_computed_mm,
                  "auto: points whose distance to an earlier point stays within this (mm) are computed, not measured; 0: off")
      ->capture_default_str();
  cmd->add_option("--s", args->s, "tuning parameter s of eq. (5) for both criteria (default 1)");
  cmd->add_option("--s-distance", args->s_distance, "s for the distance criterion R^E");
  cmd->add_option("--s-coherence", args->s_coherence, "s for the coherence criterion R^c");
  cmd->add_option("--up", args->up,
                  "the vertical: auto (the floor under the motion when that is clear, else the file's convention), "
                  "floor (the floor rule's estimate, clear or not), file (y for .trc, z otherwise), or x|y|z")
      ->capture_default_str();
  cmd->add_option("--root", args->root, "marker label to use as P0 instead of the peak marker");
  cmd->add_option("--gmm", args->gmm, "mixture selector: bic, aic, fj (Figueiredo-Jain) or fixed:K")->capture_default_str();
  cmd->add_option("--gmm-kmax", args->gmm_kmax, "largest number of components")->capture_default_str();
  cmd->add_option("--gmm-tolerance", args->gmm_tolerance,
                  "EM stops when a step changes the mean log-likelihood per value by less (nats); 1e-5 selected better in experiments 01 and 03")
      ->capture_default_str();
  cmd->add_option("--fj-tolerance", args->fj_tolerance, "Figueiredo-Jain: relative change of the message length that ends a level (until issue 11: 1e-7)")
      ->capture_default_str();
  cmd->add_option("--gmm-transform", args->gmm_transform, "fit identity (the paper) or log values")->capture_default_str();
  cmd->add_option("--cosine", args->cosine, "cosine denominator: product (true cosine) or sum (eq. 2 as printed)")
      ->capture_default_str();
  cmd->add_option("--quantile", args->quantile, "percentile definition: linear|lower|higher|nearest|midpoint")
      ->capture_default_str();
  cmd->add_option("--min-common-frames", args->min_common_frames, "fewer shared usable frames make a pair unknown")
      ->capture_default_str();
  cmd->add_option("--gradient-lag", args->gradient_lag, "frames between the positions of a gradient in R^c (the paper: 1)")
      ->capture_default_str();
  cmd->add_option("--min-motion", args->min_motion_mm, "refuse captures where no marker moves this far (mm); 0: off")
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "seed of the mixture fits")->capture_default_str();
  cmd->add_option("--threads", args->threads, "threads for the pairwise statistics, the floor search, the static-frame search, the mixture fits and auto's rigid-body tests (0: all cores); the result does not depend on it")->capture_default_str();
}

FbmOptions InferOptionsFromArgs(const InferArgs& args) {
  const InferArgs* a = &args;
  FbmOptions o;
  ParseAutoOptions(*a, &o);
  // --up: checked here; applied with the capture.
  if (a->up != "auto" && a->up != "floor" && a->up != "file" && !ParseAxis(a->up)) {
    throw Error("--up: expected auto, floor, file, x, y or z, got '" + a->up + "'");
  }
  const double s = a->s.value_or(1.0);
  o.s_distance = a->s_distance.value_or(s);
  o.s_coherence = a->s_coherence.value_or(s);
  if (!ParseMixtureSelector(a->gmm, &o.gmm)) throw Error("--gmm: expected fj, bic, aic or fixed:K, got '" + a->gmm + "'");
  if (a->gmm_transform == "log") {
    o.gmm.transform = MixtureTransform::kLog;
  } else if (a->gmm_transform != "identity") {
    throw Error("--gmm-transform: expected identity or log, got '" + a->gmm_transform + "'");
  }
  o.gmm.kmax = a->gmm_kmax;
  o.gmm.em.tolerance = a->gmm_tolerance;
  o.gmm.fj_tolerance = a->fj_tolerance;
  o.gmm.em.seed = a->seed;
  if (a->cosine == "product") {
    o.ranges.cosine = CosineDenominator::kProductOfNorms;
  } else if (a->cosine == "sum") {
    o.ranges.cosine = CosineDenominator::kSumOfNorms;
  } else {
    throw Error("--cosine: expected product or sum, got '" + a->cosine + "'");
  }
  const auto q = ParseQuantileMethod(a->quantile);
  if (!q) throw Error("--quantile: unknown method '" + a->quantile + "'");
  o.ranges.quantile = *q;
  o.ranges.min_common_frames = a->min_common_frames;
  o.ranges.gradient_lag_frames = a->gradient_lag;
  o.ranges.num_threads = a->threads;
  o.tdcb.num_threads = a->threads;
  o.gmm.num_threads = a->threads;
  o.min_motion_mm = a->min_motion_mm;

  return o;
}

void ApplyCaptureInferOptions(const InferArgs& args, const Capture& capture, const std::string& file, FbmOptions* options) {
  const Capture& cap = capture;
  if (args.up == "auto") {
    options->vertical = VerticalRule::kAuto;
  } else if (args.up == "floor") {
    options->vertical = VerticalRule::kFloor;
  } else if (args.up == "file") {
    options->vertical = VerticalRule::kGiven;
    options->tdcb.up_direction = ConventionalVertical(cap);
  } else {
    const auto axis = ParseAxis(args.up);
    if (!axis) throw Error("--up: expected auto, floor, file, x, y or z, got '" + args.up + "'");
    options->vertical = VerticalRule::kGiven;
    options->tdcb.up = *axis;
  }
  if (!args.root.empty()) {
    options->tdcb.root_marker = cap.FindMarker(args.root);
    if (options->tdcb.root_marker < 0) throw Error("--root: " + file + " has no marker '" + args.root + "'");
  }
  std::string error;
  if (!options->IsValid(&error)) throw Error(error);
}

}  // namespace fbm::cli
