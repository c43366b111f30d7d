// fbm infer FILE: the seed paper's FBM inference on one capture.
#include <cstdio>
#include <iostream>

#include "experiments/fbm/commands.h"
#include "fbm/core/error.h"
#include "fbm/io/capture_io.h"
#include "fbm/io/file.h"
#include "fbm/io/model_io.h"
#include "fbm/structure/pipeline.h"

namespace fbm::cli {
namespace {

struct InferArgs {
  std::string file, model_out, dot_out, matrices_prefix;
  std::optional<double> s, s_distance, s_coherence;
  std::string up = "auto", root, gmm = "bic", gmm_transform = "identity", cosine = "product", quantile = "linear";
  int gmm_kmax = 6;
  double gmm_tolerance = EmOptions{}.tolerance;
  double fj_tolerance = FigueiredoJainOptions{}.tolerance;
  int min_common_frames = 20;
  int gradient_lag = 1;
  double auto_allowance = 0.08;
  int threads = 0;
  double min_motion_mm = 20.0;
  std::uint64_t seed = 1;
  bool drop_unseen = false, strict = false;
  std::string method = "paper";
  std::string auto_gmm = "bic", auto_clustering = "complete", auto_parents = "votes", auto_transform = "log";
  bool auto_coherence = false, auto_refine = false, auto_no_rigid_cores = false, auto_no_rejoin = false;
  double auto_veto = 1.0;
  std::string auto_axis_markers = "off";
  double auto_min_rotation = 3.0;
  double auto_noise_floor = 1.25, auto_min_valid = 0.25;
  ReadOptions read;
};

}  // namespace

void PrintModelSummary(const FbmModel& m) {
  std::printf("%s: %d markers, %d frames at %.4g Hz\n", m.source.file.c_str(), m.source.markers, m.source.frames,
              m.source.rate_hz);
  for (const FbmThreshold* t : {&m.distance_threshold, &m.coherence_threshold}) {
    std::printf("threshold %-9s T = %.4g (s = %g, mu1 = %.4g, o = %.4g%s, %zu components by %s over %d pairs)%s%s\n",
                t->criterion.c_str(), t->value, t->s, t->mu1, t->crossing, t->transform == "log" ? " in log" : "",
                t->components.size(), t->selector.c_str(), t->num_values, t->note.empty() ? "" : ": ", t->note.c_str());
  }
  std::printf("peak marker P0: %s; %zu groups, root G%d\n\n", m.markers[m.peak_marker].c_str(), m.groups.size(),
              m.root_group);
  for (const auto& g : m.groups) {
    std::string markers;
    for (std::size_t k = 0; k < g.markers.size(); ++k) markers += (k ? " " : "") + m.markers[g.markers[k]];
    std::string parent = g.parent < 0 ? "root" : "parent G" + std::to_string(g.parent);
    if (g.parent >= 0) {
      int total = 0;
      for (const auto& [h, c] : g.votes) total += c;
      const auto it = g.votes.find(g.parent);
      parent += " (" + std::to_string(it == g.votes.end() ? 0 : it->second) + "/" + std::to_string(total) + " votes)";
    }
    std::printf("G%-3d %-28s %s\n", g.id, parent.c_str(), markers.c_str());
  }
  if (!m.unassigned.empty()) {
    std::string u;
    for (int k : m.unassigned) u += " " + m.markers[k];
    std::printf("unassigned:%s\n", u.c_str());
  }
  if (!m.computed.empty()) {
    std::string u;
    for (int k : m.computed) u += " " + m.markers[k];
    std::printf("computed (left out):%s\n", u.c_str());
  }
  for (const auto& n : m.source.notes) std::printf("note: %s\n", n.c_str());
  for (const auto& n : m.notes) std::printf("note: %s\n", n.c_str());
}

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
  } else if (a.auto_parents != "tree") {
    throw Error("--auto-parents: expected tree or votes, got '" + a.auto_parents + "'");
  }
  {
    bool known = false;
    for (auto rule : {AxisMarkerRule::kOff, AxisMarkerRule::kAccepted, AxisMarkerRule::kRigid, AxisMarkerRule::kBetter,
                      AxisMarkerRule::kEvery}) {
      if (a.auto_axis_markers == AxisMarkerRuleName(rule)) x.axis_markers = rule, known = true;
    }
    if (!known) throw Error("--auto-axis-markers: expected off, accepted, rigid, better or every, got '" + a.auto_axis_markers + "'");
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
  x.max_share_above = a.auto_veto;
  x.noise_floor_factor = a.auto_noise_floor;
  x.min_valid_fraction = a.auto_min_valid;
  x.deformation_allowance = a.auto_allowance;
  x.rigid_cores = !a.auto_no_rigid_cores;
  x.min_rotation_deg = a.auto_min_rotation;
  x.gmm.em.seed = a.seed;
}

}  // namespace

void AddInferCommand(CLI::App& app) {
  auto a = std::make_shared<InferArgs>();
  CLI::App* cmd = app.add_subcommand("infer", "infer the FBM (body parts and their tree) of a capture");
  cmd->add_option("FILE", a->file, "capture (.c3d, .trc, .tsv)")->required();
  cmd->add_option("-o,--output", a->model_out, "write the model as JSON (without: print a summary)");
  cmd->add_option("--dot", a->dot_out, "write the tree as Graphviz DOT");
  cmd->add_option("--matrices", a->matrices_prefix, "write PREFIX_distance_range.csv and PREFIX_coherence_range.csv");
  cmd->add_option("--method", a->method, "paper (the seed paper's method, as published) or auto (tuning-free)")
      ->capture_default_str();
  cmd->add_option("--auto-clustering", a->auto_clustering,
                  "auto: complete|average|single linkage, or scan (the paper's first-marker scan)")
      ->capture_default_str();
  cmd->add_option("--auto-parents", a->auto_parents, "auto: votes (the paper's) or tree (minimum spanning tree)")
      ->capture_default_str();
  cmd->add_option("--auto-transform", a->auto_transform, "auto: fit the threshold mixture to log or identity values")
      ->capture_default_str();
  cmd->add_option("--auto-gmm", a->auto_gmm, "auto: selector of the threshold mixture (bic, aic, fj, fixed:K)")
      ->capture_default_str();
  cmd->add_flag("--auto-no-rigid-cores", a->auto_no_rigid_cores,
                "auto: let rigid clusters merge through the deformation allowance");
  cmd->add_option("--auto-min-rotation", a->auto_min_rotation,
                  "auto: rigid cores turning less than this (deg, or 3 noise sd) against each other are one part; 0: never")
      ->capture_default_str();
  cmd->add_flag("--auto-coherence", a->auto_coherence, "auto: judge pairs by R^c as well as R^E");
  cmd->add_option("--auto-axis-markers", a->auto_axis_markers,
                  "auto: markers a group's parent accepts move to it (joint-axis landmarks): off, accepted, rigid, better or every")
      ->capture_default_str();
  cmd->add_flag("--auto-no-rejoin", a->auto_no_rejoin,
                "auto: do not join pieces of one body part (clusters that turn or move against each other no more than the allowance explains)");
  cmd->add_option("--auto-veto", a->auto_veto,
                  "auto: two clusters do not merge when more than this share of their pairs is above its limit; 1: off")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_flag("--auto-refine", a->auto_refine, "auto: move single markers to the cluster they fit best afterwards");
  cmd->add_option("--auto-noise-floor", a->auto_noise_floor, "auto: a pair's limit is at least F x its noise floor; 0: off")
      ->capture_default_str();
  cmd->add_option("--auto-min-valid", a->auto_min_valid, "auto: a lone marker seen in fewer than this share of frames is unassigned")
      ->capture_default_str();
  cmd->add_option("--s", a->s, "tuning parameter s of eq. (5) for both criteria (default 1)");
  cmd->add_option("--s-distance", a->s_distance, "s for the distance criterion R^E");
  cmd->add_option("--s-coherence", a->s_coherence, "s for the coherence criterion R^c");
  cmd->add_option("--up", a->up,
                  "the vertical: auto (the floor under the motion when that is clear, else the file's convention), "
                  "floor (the floor rule's estimate, clear or not), file (y for .trc, z otherwise), or x|y|z")
      ->capture_default_str();
  cmd->add_option("--root", a->root, "marker label to use as P0 instead of the peak marker");
  cmd->add_option("--gmm", a->gmm, "mixture selector: bic, aic, fj (Figueiredo-Jain) or fixed:K")->capture_default_str();
  cmd->add_option("--gmm-kmax", a->gmm_kmax, "largest number of components")->capture_default_str();
  cmd->add_option("--gmm-tolerance", a->gmm_tolerance,
                  "EM stops when a step changes the mean log-likelihood per value by less (nats); 1e-5 selected better in experiments 01 and 03")
      ->capture_default_str();
  cmd->add_option("--fj-tolerance", a->fj_tolerance, "Figueiredo-Jain: relative change of the message length that ends a level (until issue 11: 1e-7)")
      ->capture_default_str();
  cmd->add_option("--gmm-transform", a->gmm_transform, "fit identity (the paper) or log values")->capture_default_str();
  cmd->add_option("--cosine", a->cosine, "cosine denominator: product (true cosine) or sum (eq. 2 as printed)")
      ->capture_default_str();
  cmd->add_option("--quantile", a->quantile, "percentile definition: linear|lower|higher|nearest|midpoint")
      ->capture_default_str();
  cmd->add_option("--min-common-frames", a->min_common_frames, "fewer shared usable frames make a pair unknown")
      ->capture_default_str();
  cmd->add_option("--gradient-lag", a->gradient_lag, "frames between the positions of a gradient in R^c (the paper: 1)")
      ->capture_default_str();
  cmd->add_option("--auto-allowance", a->auto_allowance,
                  "auto: a pair's limit is at least this share of the median R^E (deformation allowance); 0: off")
      ->capture_default_str();
  cmd->add_option("--min-motion", a->min_motion_mm, "refuse captures where no marker moves this far (mm); 0: off")
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "seed of the mixture fits")->capture_default_str();
  cmd->add_option("--threads", a->threads, "threads for the pairwise statistics and the mixture fits (0: all cores); the result does not depend on it")->capture_default_str();
  cmd->add_flag("--drop-unseen", a->drop_unseen, "drop markers that are valid in no frame (the default; kept for scripts)");
  cmd->add_flag("--strict", a->strict, "refuse a capture with a marker that is valid in no frame instead of dropping it");
  AddReadOptions(cmd, &a->read);
  cmd->callback([a] {
    for (const auto& out : {a->model_out, a->dot_out,
                            a->matrices_prefix.empty() ? std::string() : a->matrices_prefix + "_distance_range.csv"}) {
      CheckOutputPath(out, {a->file});
    }
    Capture cap = ReadCapture(a->file, a->read);
    FbmOptions o;
    ParseAutoOptions(*a, &o);
    std::vector<std::string> dropped;
    if (!a->strict) cap = DropNeverSeenMarkers(std::move(cap), &dropped);
    if (!dropped.empty()) {
      std::fprintf(stderr, "fbm: note: %s: %zu markers are never seen and were dropped (--strict refuses):", a->file.c_str(),
                   dropped.size());
      for (std::size_t k = 0; k < dropped.size() && k < 8; ++k) std::fprintf(stderr, " %s", dropped[k].c_str());
      std::fprintf(stderr, "%s\n", dropped.size() > 8 ? " ..." : "");
    }
    const double s = a->s.value_or(1.0);
    o.s_distance = a->s_distance.value_or(s);
    o.s_coherence = a->s_coherence.value_or(s);
    if (a->up == "auto") {
      o.vertical = VerticalRule::kAuto;
    } else if (a->up == "floor") {
      o.vertical = VerticalRule::kFloor;
    } else if (a->up == "file") {
      o.vertical = VerticalRule::kGiven;
      o.tdcb.up_direction = ConventionalVertical(cap);
    } else {
      const auto axis = ParseAxis(a->up);
      if (!axis) throw Error("--up: expected auto, floor, file, x, y or z, got '" + a->up + "'");
      o.vertical = VerticalRule::kGiven;
      o.tdcb.up = *axis;
    }
    if (!a->root.empty()) {
      o.tdcb.root_marker = cap.FindMarker(a->root);
      if (o.tdcb.root_marker < 0) throw Error("--root: " + a->file + " has no marker '" + a->root + "'");
    }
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
    o.gmm.num_threads = a->threads;
    o.automatic.gmm.num_threads = a->threads;
    o.min_motion_mm = a->min_motion_mm;
    std::string error;
    if (!o.IsValid(&error)) throw Error(error);

    FbmResult r = InferFbm(o, cap);
    r.model.unseen = dropped;
    if (!dropped.empty()) r.model.notes.push_back(std::to_string(dropped.size()) + " never-seen markers dropped (unseen)");
    if (!a->matrices_prefix.empty()) {
      WriteFileAtomically(a->matrices_prefix + "_distance_range.csv",
                          EncodeLabelledMatrixCsv(cap.labels, r.ranges.distance_range));
      WriteFileAtomically(a->matrices_prefix + "_coherence_range.csv",
                          EncodeLabelledMatrixCsv(cap.labels, r.ranges.coherence_range));
    }
    if (!a->dot_out.empty()) WriteFileAtomically(a->dot_out, ModelToDot(r.model));
    if (!a->model_out.empty()) {
      WriteModelJson(r.model, a->model_out);
      std::printf("wrote %s: %zu groups\n", a->model_out.c_str(), r.model.groups.size());
    } else {
      if (!dropped.empty()) std::printf("dropped %zu never-seen markers\n", dropped.size());
      PrintModelSummary(r.model);
    }
  });
}

}  // namespace fbm::cli
