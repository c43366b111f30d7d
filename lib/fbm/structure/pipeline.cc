#include "fbm/structure/pipeline.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <thread>

#include "fbm/core/error.h"
#include "fbm/core/internal/parallel.h"
#include "fbm/structure/range_threshold.h"
#include "fbm/stats/quantile.h"
#include "fbm/structure/parent_votes.h"
#include "fbm/structure/sibling_clusters.h"

namespace fbm {
namespace {

// The norm of a marker's per-axis 1-99 percentile ranges: how far it moves, robust to spikes.
double MotionExtent(const Trajectories& t, int m) {
  std::vector<double> v;
  double sq = 0;
  for (int c = 0; c < 3; ++c) {
    v.clear();
    const float* p = t.MarkerData(m);
    const std::uint8_t* valid = t.MarkerValidity(m);
    for (int f = 0; f < t.NumFrames(); ++f) {
      if (valid[f]) v.push_back(p[3 * f + c]);
    }
    if (v.empty()) return 0.0;
    const double r = InterPercentileRange(v, 1.0, 99.0);
    sq += r * r;
  }
  return std::sqrt(sq);
}

nlohmann::json Json(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// The angle between two unit vectors, degrees.
double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.dot(b), -1.0, 1.0)) * 180.0 / 3.14159265358979323846;
}

// Thresholds (eq. 5), sibling clustering and parent voting, as the seed paper describes them.
void InferPaperStructure(const FbmOptions& options, const FbmResult& r, const PaperMixtures* fitted, FbmModel* out) {
  FbmModel& model = *out;
  const PaperMixtures own = fitted ? PaperMixtures{} : FitPaperMixtures(options, r.ranges);
  const PaperMixtures& mixtures = fitted ? *fitted : own;
  model.distance_threshold = RangeThreshold(mixtures.distance, options.s_distance);
  model.coherence_threshold = RangeThreshold(mixtures.coherence, options.s_coherence);

  const auto groups = ComputeSiblingClusters(r.tdcb.order, r.ranges.distance_range, r.ranges.coherence_range,
                                             model.distance_threshold.value, model.coherence_threshold.value);
  int root = 0;
  for (int g = 0; g < static_cast<int>(groups.size()); ++g) {
    if (std::find(groups[g].begin(), groups[g].end(), r.tdcb.peak_marker) != groups[g].end()) root = g;
  }
  const ParentVotesResult votes = ComputeParentVotes(groups, r.ranges.distance_range, root);
  for (int g = 0; g < static_cast<int>(groups.size()); ++g) {
    model.groups.push_back({g, groups[g], groups[g].front(), votes.parent[g], votes.votes[g]});
  }
  model.root_group = root;
  model.notes.insert(model.notes.end(), votes.notes.begin(), votes.notes.end());
}

}  // namespace

std::string_view VerticalRuleName(VerticalRule rule) {
  switch (rule) {
    case VerticalRule::kAuto: return "auto";
    case VerticalRule::kFloor: return "floor";
    case VerticalRule::kGiven: return "given";
  }
  return "?";
}

bool FbmOptions::IsValid(std::string* error) const {
  if (!ranges.IsValid(error) || !gmm.IsValid(error) || !tdcb.IsValid(error)) return false;
  if (method == FbmMethod::kAuto && !automatic.IsValid(error)) return false;
  if (!std::isfinite(s_distance) || !std::isfinite(s_coherence)) {
    *error = "s must be finite";
    return false;
  }
  if (!(min_motion_mm >= 0)) {
    *error = "min_motion_mm must be >= 0";
    return false;
  }
  return true;
}

nlohmann::json FbmOptions::ToJson() const {
  nlohmann::json j = {
      {"method", method == FbmMethod::kPaper ? "paper" : "auto"},
      {"distance_percentiles", {ranges.distance_low_percent, ranges.distance_high_percent}},
      {"coherence_percentiles", {ranges.coherence_low_percent, ranges.coherence_high_percent}},
      {"cosine", ranges.cosine == CosineDenominator::kProductOfNorms ? "product" : "sum"},
      {"quantile_method", std::string(QuantileMethodName(ranges.quantile))},
      {"min_common_frames", ranges.min_common_frames},
      {"gradient_lag_frames", ranges.gradient_lag_frames},
      {"gmm", gmm.SelectorName()},
      {"gmm_kmax", gmm.kmax},
      {"gmm_min_values_per_component", gmm.min_values_per_component},
      {"gmm_transform", gmm.TransformName()},
      {"em", {{"starts", gmm.em.num_starts}, {"max_iterations", gmm.em.max_iterations},
              {"tolerance", gmm.em.tolerance}, {"min_sd_fraction", gmm.em.min_sd_fraction},
              {"min_sd_absolute", gmm.em.min_sd_absolute}, {"max_support_points", gmm.em.max_support_points},
              {"seed", gmm.em.seed}, {"acceleration", gmm.em.acceleration == EmAcceleration::kSquarem ? "squarem" : "none"}}},
      {"fj_tolerance", gmm.fj_tolerance},
      {"s_distance", s_distance},
      {"s_coherence", s_coherence},
      {"up", std::string(AxisName(tdcb.up))},
      {"vertical", std::string(VerticalRuleName(vertical))},
      {"root_marker", tdcb.root_marker},
      {"tdcb_buckets", tdcb.num_buckets},
      {"min_motion_mm", min_motion_mm},
  };
  if (method == FbmMethod::kAuto) j["auto"] = automatic.ToJson();
  return j;
}

Capture DropNeverSeenMarkers(Capture cap, std::vector<std::string>* dropped) {
  std::vector<int> keep;
  for (int m = 0; m < cap.NumMarkers(); ++m) {
    if (cap.points.NumValid(m) > 0) {
      keep.push_back(m);
    } else {
      dropped->push_back(cap.labels[m]);
    }
  }
  if (static_cast<int>(keep.size()) == cap.NumMarkers()) return cap;  // nothing to drop: no copy
  // The per-marker arrays moved out first: the rest of `cap` (its metadata) moves into `out`, so
  // that only the kept markers' samples are copied (copying `cap` whole held the samples three
  // times at once).
  const Trajectories points = std::move(cap.points);
  const std::vector<std::string> labels = std::move(cap.labels), descriptions = std::move(cap.descriptions);
  const std::vector<std::uint8_t> residual_steps = std::move(cap.residual_steps), camera_masks = std::move(cap.camera_masks);
  Capture out = std::move(cap);
  out.points = points.SelectMarkers(keep);
  out.labels.clear();
  out.descriptions.clear();
  out.residual_steps.clear();
  out.camera_masks.clear();
  const std::size_t nf = static_cast<std::size_t>(points.NumFrames());
  for (int m : keep) {
    out.labels.push_back(labels[m]);
    if (m < static_cast<int>(descriptions.size())) out.descriptions.push_back(descriptions[m]);
    if (!residual_steps.empty()) {
      out.residual_steps.insert(out.residual_steps.end(), residual_steps.begin() + static_cast<long>(m * nf),
                                residual_steps.begin() + static_cast<long>((m + 1) * nf));
      out.camera_masks.insert(out.camera_masks.end(), camera_masks.begin() + static_cast<long>(m * nf),
                              camera_masks.begin() + static_cast<long>((m + 1) * nf));
    }
  }
  if (out.descriptions.size() != keep.size()) out.descriptions.clear();
  return out;
}

FbmResult InferFbm(const FbmOptions& options, const Capture& cap) {
  const std::string& name = cap.source.path.empty() ? std::string("capture") : cap.source.path;
  std::string error;
  if (!options.IsValid(&error)) throw Error(error);
  const Trajectories& t = cap.points;
  const int M = t.NumMarkers();
  if (M < 2) throw Error(name + ": FBM needs at least 2 markers, the capture has " + std::to_string(M));
  if (t.NumFrames() < options.ranges.min_common_frames + 1) {
    throw Error(name + ": too few frames (" + std::to_string(t.NumFrames()) + "); FBM needs at least " +
                std::to_string(options.ranges.min_common_frames + 1));
  }
  std::vector<std::string> unseen;
  for (int m = 0; m < M; ++m) {
    if (t.NumValid(m) == 0) unseen.push_back(cap.labels[m]);
  }
  if (!unseen.empty()) {
    throw Error(name + ": marker '" + unseen[0] + "' is never seen" +
                (unseen.size() > 1 ? " (and " + std::to_string(unseen.size() - 1) + " more)" : "") +
                "; fbm infer drops never-seen markers unless --strict");
  }
  if (options.tdcb.root_marker >= M) throw Error(name + ": root marker index out of range");
  if (options.min_motion_mm > 0) {
    // One marker that moves enough settles it; only a static capture has every marker measured.
    double most = 0;
    for (int m = 0; m < M && most < options.min_motion_mm; ++m) most = std::max(most, MotionExtent(t, m));
    if (most < options.min_motion_mm) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "static capture: no marker moves more than %.1f mm (the minimum is %.1f mm)", most,
                    options.min_motion_mm);
      throw Error(name + ": " + buf);
    }
  }

  FbmResult r;
  PairwiseRangeOptions ranges = options.ranges;
  // Auto judges pairs by R^E alone unless asked to use R^c: R^c is then not computed.
  if (options.method == FbmMethod::kAuto && !options.keep_coherence_range) {
    ranges.coherence = false;
  }
  r.ranges = ComputePairwiseRanges(ranges, t);
  TdcbOptions tdcb = options.tdcb;
  const VerticalEstimate estimate = EstimateVertical(t, options.ranges.num_threads);
  const Eigen::Vector3d file_up = ConventionalVertical(cap);
  const std::string file_source =
      "the convention of ." + (cap.source.format.empty() ? std::string("c3d") : cap.source.format) + " files";
  std::string how;
  switch (options.vertical) {
    case VerticalRule::kFloor:
      tdcb.up_direction = estimate.up;
      how = estimate.confident ? "detected (floor rule, confident)" : "detected (floor rule, not confident)";
      break;
    case VerticalRule::kAuto:
      tdcb.up_direction = estimate.confident ? estimate.up : file_up;
      how = estimate.confident ? "detected (floor rule, confident)"
                               : "the file's convention (the floor rule is not confident)";
      break;
    case VerticalRule::kGiven:
      how = tdcb.up_direction ? "given as a direction" : "given as an axis";
      break;
  }
  const Eigen::Vector3d used = tdcb.up_direction ? tdcb.up_direction->normalized() : AxisVector(tdcb.up);
  nlohmann::json vertical = {{"up", Json(used)},
                             {"how", how},
                             {"estimate", {{"up", Json(estimate.up)},
                                           {"nearest_axis", estimate.nearest_axis},
                                           {"angle_to_axis_deg", estimate.angle_to_axis_deg},
                                           {"floor_spread_mm", estimate.floor_spread_mm},
                                           {"ratio_opposite", estimate.ratio_opposite},
                                           {"ratio_other", estimate.ratio_other},
                                           {"contact_extent_mm", estimate.contact_extent_mm},
                                           {"spans_floor", estimate.spans_floor},
                                           {"confident", estimate.confident},
                                           {"frames_used", estimate.frames_used}}}};
  const double to_estimate = AngleDeg(used, estimate.up);
  vertical["angle_to_estimate_deg"] = to_estimate;
  nlohmann::json convention = {{"up", Json(file_up)}, {"from", file_source}};
  if (const auto x_screen = StatedScreenAxis(cap, "X_SCREEN")) convention["c3d_x_screen"] = Json(*x_screen);
  if (const auto screen = StatedScreenVertical(cap)) {
    convention["c3d_y_screen"] = Json(*screen);
    // The check of the detection against what the file shows upwards.
    convention["y_screen_to_estimate_deg"] = AngleDeg(*screen, estimate.up);
  }
  const double angle = AngleDeg(used, file_up);
  convention["angle_to_used_deg"] = angle;
  r.tdcb = ComputeTdcbOrder(tdcb, t);
  InferFbmStructure(options, cap, nullptr, &r);
  r.model.vertical = vertical;
  r.model.source.vertical_convention = convention;
  if (angle > 30.0) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "the vertical used is %.0f deg from the one %s implies", angle, file_source.c_str());
    r.model.source.notes.push_back(buf);
  }
  if (estimate.confident && to_estimate > 30.0) {
    char buf[240];
    std::snprintf(buf, sizeof buf,
                  "the floor under the motion suggests %s as the vertical, %.0f deg from the one used; check --up",
                  estimate.nearest_axis.c_str(), to_estimate);
    r.model.notes.push_back(buf);
  }
  return r;
}

PaperMixtures FitPaperMixtures(const FbmOptions& options, const PairwiseRanges& ranges) {
  // The two mixtures are independent: fit side by side, each sharing its starts out over all the
  // threads, so that the one that finishes first leaves the cores to the other. On the 400 x
  // 30 000 chain 269 ms against 302 ms with a thread each (R^c's mixture takes longer there than
  // R^E's); level on the dense human (207 against 205 ms).
  PaperMixtures m;
  const int threads = options.gmm.num_threads > 0 ? options.gmm.num_threads : internal::HardwareThreads();
  internal::RunOnThreads(std::min(2, threads), [&](int t) {
    if (t == 0) m.distance = FitRangeMixture("distance", options.gmm, ranges.distance_range);
    if (t == 1 || threads == 1) m.coherence = FitRangeMixture("coherence", options.gmm, ranges.coherence_range);
  });
  return m;
}

void InferFbmStructure(const FbmOptions& options, const Capture& cap, const PaperMixtures* mixtures, FbmResult* result) {
  FbmResult& r = *result;
  const Trajectories& t = cap.points;
  const int M = t.NumMarkers();
  FbmModel& model = r.model;
  model = FbmModel{};
  model.fbm_version = FBM_VERSION;
  model.source = {cap.source.path, cap.source.format, t.NumFrames(), M, cap.rate_hz, nlohmann::json::object(), {}};
  model.markers = cap.labels;
  for (int m : r.tdcb.order) model.tdcb.push_back({m, r.tdcb.d_td[m], r.tdcb.d_cb[m], r.tdcb.bucket[m]});
  model.peak_marker = r.tdcb.peak_marker;
  model.static_frame = r.tdcb.static_frame;
  model.up_axis = NearestAxisName(r.tdcb.up_used).substr(1);  // the axis letter, as model.json records it
  if (!r.tdcb.note.empty()) model.notes.push_back(r.tdcb.note);
  model.unknown_pairs = r.ranges.unknown_pairs;
  if (!model.unknown_pairs.empty()) {
    model.notes.push_back(std::to_string(model.unknown_pairs.size()) + " marker pairs share fewer than " +
                          std::to_string(options.ranges.min_common_frames) + " usable frames and have no statistics");
  }
  model.method = options.method == FbmMethod::kPaper ? "paper" : "auto";
  if (options.method == FbmMethod::kAuto) {
    InferAutoStructure(options.automatic, options.ranges, t, r.ranges, r.tdcb, &model);
  } else {
    InferPaperStructure(options, r, mixtures, &model);
  }
  model.options = options.ToJson();
}

}  // namespace fbm
