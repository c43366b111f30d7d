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
  if (a.auto_clustering == "scan") {
    x.clustering = AutoClustering::kScan;
  } else if (!ParseLinkage(a.auto_clustering, &x.linkage)) {
    throw Error("--auto-clustering: expected average, single, complete or scan, got '" + a.auto_clustering + "'");
  }
  if (a.auto_parents == "votes") {
    x.parents = ParentRule::kVotes;
  } else if (a.auto_parents == "tree") {
    x.parents = ParentRule::kSpanningTree;
  } else if (a.auto_parents == "nearest") {
    x.parents = ParentRule::kNearestTree;
  } else {
    throw Error("--auto-parents: expected nearest, tree or votes, got '" + a.auto_parents + "'");
  }
  {
    bool known = false;
    for (auto rule : {AxisMarkerRule::kOff, AxisMarkerRule::kAccepted, AxisMarkerRule::kRigid, AxisMarkerRule::kBetter,
                      AxisMarkerRule::kEvery, AxisMarkerRule::kRigidEvery, AxisMarkerRule::kBridge}) {
      if (a.auto_axis_markers == AxisMarkerRuleName(rule)) x.axis_markers = rule, known = true;
    }
    if (!known) throw Error("--auto-axis-markers: expected off, accepted, rigid, better, every, rigid-every or bridge, got '" + a.auto_axis_markers + "'");
  }
  if (a.auto_transform == "identity") {
    x.gmm.transform = MixtureTransform::kIdentity;
  } else if (a.auto_transform != "log") {
    throw Error("--auto-transform: expected log or identity, got '" + a.auto_transform + "'");
  }
  const MixtureTransform transform = x.gmm.transform;
  if (!ParseMixtureSelector(a.auto_gmm, &x.gmm)) throw Error("--auto-gmm: expected fj, bic, aic or fixed:K, got '" + a.auto_gmm + "'");
  x.gmm.transform = transform;
  x.use_coherence = a.auto_coherence;
  x.refine = a.auto_refine;
  x.rejoin_pieces = !a.auto_no_rejoin;
  x.joint_relink = !a.auto_no_joint_relink;
  x.relink_turning_only = !a.auto_relink_all_residuals;
  x.max_share_above = a.auto_veto;
  x.noise_floor_factor = a.auto_noise_floor;
  x.min_valid_fraction = a.auto_min_valid;
  x.deformation_allowance = a.auto_allowance;
  x.rigid_cores = !a.auto_no_rigid_cores;
  x.local_scale = !a.auto_no_local_scale;
  x.min_rotation_deg = a.auto_min_rotation;
  x.slide_min_noise = a.auto_slide_min_noise;
  x.vote_distance_weight = a.auto_vote_distance;
  x.gmm.em.seed = a.seed;
  if (a.auto_em == "plain") {
    x.UsePlainEm();
  } else if (a.auto_em != "squarem") {
    throw Error("--auto-em: expected squarem or plain, got '" + a.auto_em + "'");
  }
}

}  // namespace

void AddInferOptions(CLI::App* cmd, InferArgs* args) {
  cmd->add_option("--method", args->method, "auto (tuning-free) or paper (the seed paper's method, as published, with its s)")
      ->capture_default_str();
  cmd->add_option("--auto-clustering", args->auto_clustering,
                  "auto: complete|average|single linkage, or scan (the paper's first-marker scan)")
      ->capture_default_str();
  cmd->add_option("--auto-parents", args->auto_parents, "auto: nearest (spanning tree of the groups by mean nearest R^E), votes (the paper's) or tree (spanning tree by the smallest R^E)")
      ->capture_default_str();
  cmd->add_option("--auto-transform", args->auto_transform, "auto: fit the threshold mixture to log or identity values")
      ->capture_default_str();
  cmd->add_option("--auto-gmm", args->auto_gmm, "auto: selector of the threshold mixture (bic, aic, fj, fixed:K)")
      ->capture_default_str();
  cmd->add_option("--auto-em", args->auto_em,
                  "auto: the threshold mixture's EM: squarem (accelerated, 1 000 bins above 1 000 pairs) or plain (plain steps, 8 000 bins; before 2026-12-17)")
      ->capture_default_str();
  cmd->add_flag("--auto-no-local-scale", args->auto_no_local_scale,
                "auto: no local scale (a pair's limit not raised to the sum of its markers' smallest R^E)");
  cmd->add_flag("--auto-no-rigid-cores", args->auto_no_rigid_cores,
                "auto: let rigid clusters merge through the deformation allowance");
  cmd->add_option("--auto-vote-distance", args->auto_vote_distance,
                  "auto: the votes' spatial tie-break, rigid thresholds of R^E per median marker distance; 0: R^E alone")
      ->capture_default_str();
  cmd->add_option("--auto-min-rotation", args->auto_min_rotation,
                  "auto: rigid cores turning less than this (deg, or 3 noise sd) against each other are one part; 0: never")
      ->capture_default_str();
  cmd->add_option("--auto-slide", args->auto_slide_min_noise,
                  "auto: a rigid two-marker piece that slides without turning in a large cluster's frame (spread within the allowance, "
                  "by more than this many noise sd) joins it; 0: never")
      ->capture_default_str();
  cmd->add_flag("--auto-coherence", args->auto_coherence, "auto: judge pairs by R^c as well as R^E");
  cmd->add_option("--auto-axis-markers", args->auto_axis_markers,
                  "auto: markers a group's parent accepts move to it (joint-axis landmarks): off, accepted, rigid, better, every, rigid-every or bridge")
      ->capture_default_str();
  cmd->add_flag("--auto-no-joint-relink", args->auto_no_joint_relink,
                "auto: keep the tree of --auto-parents (do not give a group the parent whose joint explains its motion best)");
  cmd->add_flag("--auto-relink-all-residuals", args->auto_relink_all_residuals,
                "auto: let the joint relink weigh groups that do not turn against each other too (their residual is their translation's)");
  cmd->add_flag("--auto-no-rejoin", args->auto_no_rejoin,
                "auto: do not join pieces of one body part (clusters that turn or move against each other no more than the allowance explains)");
  cmd->add_option("--auto-veto", args->auto_veto,
                  "auto: two clusters do not merge when more than this share of their pairs is above its limit; 1: off")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_flag("--auto-refine", args->auto_refine, "auto: move single markers to the cluster they fit best afterwards");
  cmd->add_option("--auto-noise-floor", args->auto_noise_floor, "auto: a pair's limit is at least F x its noise floor; 0: off")
      ->capture_default_str();
  cmd->add_option("--auto-min-valid", args->auto_min_valid, "auto: a lone marker seen in fewer than this share of frames is unassigned")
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
  cmd->add_option("--auto-allowance", args->auto_allowance,
                  "auto: a pair's limit is at least this share of the median R^E (deformation allowance); 0: off")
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
  o.automatic.gmm.num_threads = a->threads;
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
