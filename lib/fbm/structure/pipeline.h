#pragma once
// FBM inference end to end, as the seed paper describes it: pairwise ranges (eqs. 1-3),
// thresholds from Gaussian mixtures (eq. 5), the TDCB order (eq. 4), sibling clustering and
// parent voting. Every choice the paper leaves open is an option here, with its default stated
// where the option is declared.

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "fbm/core/capture.h"
#include "fbm/core/fbm_model.h"
#include "fbm/gmm/mixture_fit.h"
#include "fbm/stats/pairwise_ranges.h"
#include "fbm/structure/auto_inference.h"
#include "fbm/structure/range_threshold.h"
#include "fbm/structure/tdcb.h"
#include "fbm/structure/vertical.h"

namespace fbm {

// The inference method: the seed paper's, exactly as published, or the tuning-free one
// (structure/auto_inference.h). Both share the ranges and the TDCB order.
enum class FbmMethod { kPaper, kAuto };

enum class VerticalRule { kAuto, kFloor, kGiven };
std::string_view VerticalRuleName(VerticalRule rule);  // "auto", "floor", "given"

struct FbmOptions {
  FbmMethod method = FbmMethod::kPaper;
  // The options of `--method auto`; unused by the paper's method.
  AutoOptions automatic;
  PairwiseRangeOptions ranges;
  // The paper's method only, from here to s_coherence:
  // the mixtures of both criteria; fitted to the raw values of the known pairs, as the paper.
  MixtureFitOptions gmm;
  // The tuning parameter s of eq. (5), per criterion; the paper's default 1.
  double s_distance = 1.0;
  double s_coherence = 1.0;
  TdcbOptions tdcb;
  // Which vertical orients the TDCB order (structure/vertical.h). kAuto, the default: the floor
  // rule's estimate when it is confident, otherwise the convention of the file's format (TRC +y,
  // C3D and TSV +z), so that the same capture gives the same FBM whatever it is stored as.
  // kFloor: the estimate, confident or not. kGiven: tdcb.up / tdcb.up_direction as set. Either way
  // the estimate is recorded in FbmModel::vertical, with a note when the vertical used is more
  // than 30 degrees from the file's convention or from a confident estimate.
  VerticalRule vertical = VerticalRule::kAuto;
  // A capture in which no marker moves more than this (the norm of its per-axis 1-99 percentile
  // ranges) is refused as static: FBM needs motion. 20 mm; 0 disables the check.
  double min_motion_mm = 20.0;
  // `--method auto` without `use_coherence` skips R^c (FbmResult::ranges then has no R^c);
  // true computes it anyway (for `fbm infer --matrices`).
  bool keep_coherence_range = false;

  bool IsValid(std::string* error) const;
  nlohmann::json ToJson() const;
};

struct FbmResult {
  FbmModel model;
  PairwiseRanges ranges;
  TdcbResult tdcb;
};

// Throws fbm::Error naming the capture's file for input FBM cannot use: fewer than 2 markers,
// too few frames, a marker never seen, a static capture.
FbmResult InferFbm(const FbmOptions& options, const Capture& capture);

// The steps after the pairwise ranges and the TDCB order, for callers that vary the method's
// options over one capture (sweeps over s): `result->ranges` and `result->tdcb` must have been
// computed from `capture` with `options.ranges` and `options.tdcb`; the model is rebuilt. With
// `mixtures` (from FitPaperMixtures with the same options) the paper's method does not refit them.
struct PaperMixtures {
  RangeMixture distance, coherence;
};
PaperMixtures FitPaperMixtures(const FbmOptions& options, const PairwiseRanges& ranges);
void InferFbmStructure(const FbmOptions& options, const Capture& capture, const PaperMixtures* mixtures,
                       FbmResult* result);

// The capture without markers that are valid in no frame; their labels go to *dropped.
Capture DropNeverSeenMarkers(Capture capture, std::vector<std::string>* dropped);

}  // namespace fbm
