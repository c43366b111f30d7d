#include "fbm/joints/model_joints.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fbm/core/error.h"
#include "fbm/core/internal/parallel.h"
#include "fbm/core/spanning_tree.h"

namespace fbm {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Groups in the subtree of g (g included) under `parent`.
std::vector<char> Subtree(const std::vector<int>& parent, int g) {
  const int n = static_cast<int>(parent.size());
  std::vector<char> in(static_cast<std::size_t>(n), 0);
  for (int h = 0; h < n; ++h) {
    for (int a = h, steps = 0; a >= 0 && steps <= n; a = parent[static_cast<std::size_t>(a)], ++steps) {
      if (a == g) {
        in[static_cast<std::size_t>(h)] = 1;
        break;
      }
    }
  }
  return in;
}

nlohmann::json Vec(const Eigen::Vector3d& v) {
  if (!v.allFinite()) return nullptr;
  return {v.x(), v.y(), v.z()};
}

nlohmann::json Mat(const Eigen::Matrix3d& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2)});
  return rows;
}

// A fit whose residual can be compared: a usable one (a hinge included: its least-squares
// minimum is attained along its axis but is well defined), or a degenerate one (a hinge when
// fit_hinges is off, a planar arc that is no hinge). Pairs that hardly move
// relative to each other fit any point, and pairs without poses have no fit.
bool HasResidual(JointStatus s) {
  return s == JointStatus::kOk || s == JointStatus::kHinge || s == JointStatus::kDegenerate;
}

nlohmann::json Num(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

}  // namespace

bool ModelJointsOptions::IsValid(std::string* error) const {
  return poses.IsValid(error) && joint.IsValid(error) && (num_threads >= 0 || (*error = "joints: num_threads must be >= 0", false));
}

nlohmann::json ModelJointsOptions::ToJson() const {
  return {{"reference_shape", poses.reference == ReferenceShape::kMeanShape ? "mean" : "static_frame"},
          {"min_markers", poses.min_markers},
          {"min_spread_mm", poses.min_spread_mm},
          {"robust_loss_mm", joint.robust_loss_mm},
          {"min_frames", joint.min_frames},
          {"min_rom_deg", joint.min_rom_deg},
          {"min_conditioning", joint.min_conditioning},
          {"fit_hinges", joint.fit_hinges},
          {"hinge_bootstrap", joint.hinge_bootstrap},
          {"max_hinge_circle_ratio", joint.max_hinge_circle_ratio},
          {"min_hinge_explained", joint.min_hinge_explained},
          {"relink", relink}};
}

std::vector<int> ModelJoints::Parents() const {
  std::vector<int> p;
  for (const auto& l : links) p.push_back(l.parent);
  return p;
}

ModelJoints FitModelJoints(const ModelJointsOptions& options, const Trajectories& trajectories, const FbmModel& model) {
  std::string error;
  if (!options.IsValid(&error)) throw Error(error);
  if (static_cast<int>(model.markers.size()) != trajectories.NumMarkers()) {
    throw Error("joints: the model has " + std::to_string(model.markers.size()) + " markers, the capture " +
                std::to_string(trajectories.NumMarkers()));
  }
  const int n = static_cast<int>(model.groups.size());
  ModelJoints out;
  out.root_group = model.root_group;
  std::vector<int> voted(static_cast<std::size_t>(n));
  for (int g = 0; g < n; ++g) {
    if (model.groups[static_cast<std::size_t>(g)].id != g) throw Error("joints: the model's groups must be numbered 0, 1, ... in order");
    voted[static_cast<std::size_t>(g)] = model.groups[static_cast<std::size_t>(g)].parent;
  }
  out.poses.resize(static_cast<std::size_t>(n));
  internal::ParallelFor(static_cast<std::size_t>(n), [&](std::size_t b, std::size_t e) {
    for (std::size_t g = b; g < e; ++g) {
      out.poses[g] = ComputeSegmentPoses(options.poses, trajectories, model.groups[g].markers, model.static_frame);
    }
  }, 1, static_cast<unsigned>(options.num_threads));

  // One fit per unordered pair (a < b, a in the parent role): SCoRE's residual is symmetric, and
  // a sphere fit exists only in the frame of the group that has a pose.
  JointCentreOptions screen = options.joint;
  screen.compute_covariance = false;
  screen.hinge_bootstrap = 0;  // intervals only for the links
  std::vector<std::pair<int, int>> pairs;
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) pairs.emplace_back(a, b);
  }
  std::vector<double> gap(pairs.size(), kInf);
  std::vector<JointStatus> status(pairs.size(), JointStatus::kOk);
  internal::ParallelFor(pairs.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      const auto [pa, pb] = pairs[i];
      const JointCentre j = FitJointCentre(screen, out.poses[static_cast<std::size_t>(pa)], out.poses[static_cast<std::size_t>(pb)], trajectories);
      status[i] = j.status;
      gap[i] = HasResidual(j.status) ? j.rms_gap_mm : kInf;
      if (options.on_pair_fitted) options.on_pair_fitted();
    }
  }, 1, static_cast<unsigned>(options.num_threads));
  auto pair_index = [n](int a, int b) {
    if (a > b) std::swap(a, b);
    // Row a holds n - 1 - a pairs; rows before it sum to a (2n - a - 1) / 2.
    const auto ua = static_cast<std::size_t>(a), un = static_cast<std::size_t>(n);
    return ua * (2 * un - ua - 1) / 2 + static_cast<std::size_t>(b - a - 1);
  };

  out.links.resize(static_cast<std::size_t>(n));
  for (int g = 0; g < n; ++g) {
    GroupLink& link = out.links[static_cast<std::size_t>(g)];
    link.group = g;
    link.voted_parent = link.parent = voted[static_cast<std::size_t>(g)];
    if (link.voted_parent < 0) continue;
    const std::vector<char> sub = Subtree(voted, g);
    double best = kInf;
    for (int h = 0; h < n; ++h) {
      if (sub[static_cast<std::size_t>(h)]) continue;
      const std::size_t i = pair_index(g, h);
      link.candidates.push_back({h, gap[i], status[i]});
      if (gap[i] < best) {
        best = gap[i];
        link.best_candidate = h;
      }
    }
    std::stable_sort(link.candidates.begin(), link.candidates.end(),
                     [](const JointCandidate& x, const JointCandidate& y) { return x.rms_gap_mm < y.rms_gap_mm; });
    const std::size_t vi = pair_index(g, link.voted_parent);
    if (status[vi] == JointStatus::kNoMotion) {
      // The voted parent moves rigidly with the group: no joint between them at all.
      if (link.best_candidate >= 0) {
        link.flagged = true;
        link.flag_reason = "no relative motion to the voted parent; group " + std::to_string(link.best_candidate) + " fits a joint";
      }
    } else if (!std::isfinite(gap[vi])) {
      link.flag_reason = std::string("not checked: the voted link has no joint fit (") + JointStatusName(status[vi]) + ")";
      if (link.best_candidate >= 0) link.flag_reason += "; group " + std::to_string(link.best_candidate) + " fits one";
    } else if (link.best_candidate >= 0 && link.best_candidate != link.voted_parent) {
      link.flagged = true;
      link.flag_reason = "group " + std::to_string(link.best_candidate) + " fits a joint better";
    }
    if (link.flagged) out.flagged_groups.push_back(g);
  }

  if (options.relink && n > 1) {
    // The minimum spanning tree from the root over the usable pairs; groups it does not reach
    // keep their voted parents.
    // Voted links the joint fits cannot judge are kept (weight 0): a group without pose, too few
    // frames, or no relative motion at all (two groups of one body part, which the votes joined).
    std::vector<double> weight = gap;
    for (int g = 0; g < n; ++g) {
      const int p = voted[static_cast<std::size_t>(g)];
      if (p < 0) continue;
      const std::size_t i = pair_index(g, p);
      if (!HasResidual(status[i])) weight[i] = 0.0;
    }
    Eigen::MatrixXd w = Eigen::MatrixXd::Constant(n, n, kInf);
    for (int u = 0; u < n; ++u) {
      for (int v = u + 1; v < n; ++v) w(u, v) = w(v, u) = weight[pair_index(u, v)];
    }
    const SpanningForest tree = MinimumSpanningForest(w, out.root_group);
    for (int g = 0; g < n; ++g) {
      if (g != out.root_group && tree.from_root[static_cast<std::size_t>(g)]) {
        out.links[static_cast<std::size_t>(g)].parent = tree.parent[static_cast<std::size_t>(g)];
      }
    }
    out.relinked = true;
  }

  // The joint of every link, with the parent in the parent role and the covariance.
  internal::ParallelFor(static_cast<std::size_t>(n), [&](std::size_t b, std::size_t e) {
    for (std::size_t g = b; g < e; ++g) {
      GroupLink& link = out.links[g];
      if (link.parent < 0) continue;
      link.joint = FitJointCentre(options.joint, out.poses[static_cast<std::size_t>(link.parent)], out.poses[g], trajectories);
    }
  }, 1, static_cast<unsigned>(options.num_threads));
  return out;
}

nlohmann::json ModelJointsToJson(const ModelJoints& joints, const FbmModel& model, const ModelJointsOptions& options) {
  nlohmann::json groups = nlohmann::json::array();
  for (std::size_t g = 0; g < joints.poses.size(); ++g) {
    const SegmentPoses& p = joints.poses[g];
    nlohmann::json labels = nlohmann::json::array();
    for (int m : p.markers) labels.push_back(model.markers[static_cast<std::size_t>(m)]);
    groups.push_back({{"id", g},
                      {"markers", labels},
                      {"pose_status", PoseStatusName(p.status)},
                      {"pose_message", p.message},
                      {"reference_frame", p.reference_frame},
                      {"pose_frames", p.NumValidFrames()},
                      {"median_pose_rms_mm", Num(p.MedianRmsMm())},
                      {"marker_noise_mm", Num(p.marker_noise_mm)},
                      {"rotation_noise_deg", Num(p.RotationNoiseRad() * 180.0 / M_PI)}});
  }
  nlohmann::json links = nlohmann::json::array();
  for (const GroupLink& l : joints.links) {
    if (l.voted_parent < 0 && l.parent < 0) continue;
    const JointCentre& j = l.joint;
    nlohmann::json cands = nlohmann::json::array();
    for (const JointCandidate& c : l.candidates) {
      cands.push_back({{"group", c.group}, {"rms_gap_mm", Num(c.rms_gap_mm)}, {"status", JointStatusName(c.status)}});
    }
    nlohmann::json radii = nlohmann::json::array();
    for (double r : j.radii_mm) radii.push_back(Num(r));
    links.push_back({{"child", l.group},
                     {"parent", l.parent},
                     {"voted_parent", l.voted_parent},
                     {"method", JointMethodName(j.method)},
                     {"status", JointStatusName(j.status)},
                     {"usable", j.IsUsable()},
                     {"message", j.message},
                     {"centre_in_parent_mm", Vec(j.centre_in_parent)},
                     {"centre_in_child_mm", Vec(j.centre_in_child)},
                     {"axis_in_parent", Vec(j.axis_in_parent)},
                     {"axis_in_child", Vec(j.axis_in_child)},
                     {"axis_ci_deg", Num(j.axis_ci_deg)},
                     {"rms_gap_mm", Num(j.rms_gap_mm)},
                     {"rom_deg", j.rom_deg},
                     {"conditioning", j.conditioning},
                     {"weak_spread_ratio", Num(j.weak_spread_ratio)},
                     {"weak_direction", Vec(j.weak_direction)},
                     {"frames_used", j.frames_used},
                     {"radii_mm", radii},
                     {"covariance_parent_mm2", j.has_covariance && j.centre_in_parent.allFinite() ? Mat(j.covariance_parent_mm2)
                                                                                                   : nlohmann::json(nullptr)},
                     {"covariance_child_mm2", j.has_covariance && j.centre_in_child.allFinite() ? Mat(j.covariance_child_mm2)
                                                                                                 : nlohmann::json(nullptr)},
                     {"candidates", cands},
                     {"best_candidate", l.best_candidate},
                     {"flagged", l.flagged},
                     {"flag_reason", l.flag_reason}});
  }
  return {{"schema", "fbm-joints"},
          {"schema_version", 1},
          {"fbm_version", FBM_VERSION},
          {"source", {{"file", model.source.file}, {"frames", model.source.frames}, {"markers", model.source.markers}}},
          {"options", options.ToJson()},
          {"root_group", joints.root_group},
          {"relinked", joints.relinked},
          {"parents", joints.Parents()},
          {"flagged_groups", joints.flagged_groups},
          {"groups", groups},
          {"joints", links}};
}

}  // namespace fbm
