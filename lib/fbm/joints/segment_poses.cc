#include "fbm/joints/segment_poses.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fbm/core/error.h"
#include "fbm/stats/rigid_fit.h"

namespace fbm {
namespace {

bool CompleteFrame(const Trajectories& t, const std::vector<int>& markers, int frame) {
  for (int m : markers) {
    if (!t.IsValid(m, frame)) return false;
  }
  return true;
}

// The complete frame nearest to `preferred`, or -1.
int NearestCompleteFrame(const Trajectories& t, const std::vector<int>& markers, int preferred) {
  const int n = t.NumFrames();
  for (int d = 0; d < n; ++d) {
    if (preferred - d >= 0 && CompleteFrame(t, markers, preferred - d)) return preferred - d;
    if (preferred + d < n && CompleteFrame(t, markers, preferred + d)) return preferred + d;
  }
  return -1;
}

Eigen::Matrix3Xd ShapeAt(const Trajectories& t, const std::vector<int>& markers, int frame) {
  Eigen::Matrix3Xd s(3, static_cast<Eigen::Index>(markers.size()));
  for (std::size_t i = 0; i < markers.size(); ++i) s.col(static_cast<Eigen::Index>(i)) = t.Position(markers[i], frame);
  return s;
}

Eigen::Matrix3Xd Centred(const Eigen::Matrix3Xd& s) { return s.colwise() - s.rowwise().mean(); }

}  // namespace

bool SegmentPosesOptions::IsValid(std::string* error) const {
  if (min_markers < 3) {
    *error = "segment poses: min_markers must be >= 3";
    return false;
  }
  if (!(min_spread_mm >= 0.0)) {
    *error = "segment poses: min_spread_mm must be >= 0";
    return false;
  }
  if (mean_shape_iterations < 1) {
    *error = "segment poses: mean_shape_iterations must be >= 1";
    return false;
  }
  return true;
}

const char* PoseStatusName(PoseStatus status) {
  switch (status) {
    case PoseStatus::kOk: return "ok";
    case PoseStatus::kTooFewMarkers: return "too_few_markers";
    case PoseStatus::kCollinear: return "collinear";
    case PoseStatus::kNoCompleteFrame: return "no_complete_frame";
    case PoseStatus::kNoValidFrame: return "no_valid_frame";
  }
  return "?";
}

int SegmentPoses::NumValidFrames() const {
  return static_cast<int>(std::count(valid.begin(), valid.end(), char{1}));
}

double SegmentPoses::MedianRmsMm() const {
  std::vector<double> r;
  for (std::size_t f = 0; f < valid.size(); ++f) {
    if (valid[f]) r.push_back(rms_mm[f]);
  }
  if (r.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::nth_element(r.begin(), r.begin() + static_cast<std::ptrdiff_t>(r.size() / 2), r.end());
  return r[r.size() / 2];
}

SegmentPoses ComputeSegmentPoses(const SegmentPosesOptions& options, const Trajectories& trajectories,
                                 const std::vector<int>& markers, int preferred_frame) {
  std::string error;
  if (!options.IsValid(&error)) throw Error(error);
  const int num_frames = trajectories.NumFrames();
  SegmentPoses poses;
  poses.markers = markers;
  poses.world_from_segment.assign(static_cast<std::size_t>(num_frames), Eigen::Isometry3d::Identity());
  poses.valid.assign(static_cast<std::size_t>(num_frames), 0);
  poses.rms_mm.assign(static_cast<std::size_t>(num_frames), std::numeric_limits<double>::quiet_NaN());
  const int n = static_cast<int>(markers.size());
  if (n < options.min_markers) {
    poses.status = PoseStatus::kTooFewMarkers;
    poses.message = std::to_string(n) + " marker(s); a pose needs " + std::to_string(options.min_markers);
    return poses;
  }
  if (num_frames == 0) {
    poses.status = PoseStatus::kNoValidFrame;
    poses.message = "no frames";
    return poses;
  }
  preferred_frame = std::clamp(preferred_frame, 0, num_frames - 1);
  poses.reference_frame = NearestCompleteFrame(trajectories, markers, preferred_frame);
  if (poses.reference_frame < 0) {
    poses.status = PoseStatus::kNoCompleteFrame;
    poses.message = "no frame has all of the group's markers";
    return poses;
  }
  Eigen::Matrix3Xd shape = Centred(ShapeAt(trajectories, markers, poses.reference_frame));
  if (!FitRigidTransform(shape, shape, options.min_spread_mm).ok) {
    poses.status = PoseStatus::kCollinear;
    poses.message = "the markers are collinear (spread < " + std::to_string(options.min_spread_mm) + " mm)";
    return poses;
  }
  if (options.reference == ReferenceShape::kMeanShape) {
    for (int it = 0; it < options.mean_shape_iterations; ++it) {
      Eigen::Matrix3Xd sum = Eigen::Matrix3Xd::Zero(3, n);
      int count = 0;
      for (int f = 0; f < num_frames; ++f) {
        if (!CompleteFrame(trajectories, markers, f)) continue;
        const Eigen::Matrix3Xd s = ShapeAt(trajectories, markers, f);
        const RigidFit fit = FitRigidTransform(s, shape, 0.0);  // frame -> current mean
        sum += fit.b_from_a * s;
        ++count;
      }
      shape = Centred(sum / static_cast<double>(count));
    }
  }
  poses.marker_in_segment = shape;

  Eigen::Matrix3Xd from(3, n), to(3, n);
  std::vector<int> which(static_cast<std::size_t>(n));
  // Residuals in the segment frame, per marker: their mean is the reference shape's own error,
  // their spread about it the per-frame noise (for rotation_noise_rad).
  Eigen::Matrix3Xd residual_sum = Eigen::Matrix3Xd::Zero(3, n);
  std::vector<double> residual_count(static_cast<std::size_t>(n), 0.0);
  double residual_sq = 0.0;
  for (int f = 0; f < num_frames; ++f) {
    int k = 0;
    for (int i = 0; i < n; ++i) {
      if (!trajectories.IsValid(markers[static_cast<std::size_t>(i)], f)) continue;
      from.col(k) = shape.col(i);
      to.col(k) = trajectories.Position(markers[static_cast<std::size_t>(i)], f);
      which[static_cast<std::size_t>(k)] = i;
      ++k;
    }
    if (k < options.min_markers) continue;
    const RigidFit fit = FitRigidTransform(from.leftCols(k), to.leftCols(k), options.min_spread_mm);
    if (!fit.ok) continue;
    poses.world_from_segment[static_cast<std::size_t>(f)] = fit.b_from_a;
    poses.valid[static_cast<std::size_t>(f)] = 1;
    poses.rms_mm[static_cast<std::size_t>(f)] = fit.rms_mm;
    if (k == n) {
      const Eigen::Isometry3d segment_from_world = fit.b_from_a.inverse();
      for (int j = 0; j < k; ++j) {
        const Eigen::Vector3d r = segment_from_world * Eigen::Vector3d(to.col(j)) - from.col(j);
        residual_sum.col(which[static_cast<std::size_t>(j)]) += r;
        residual_count[static_cast<std::size_t>(which[static_cast<std::size_t>(j)])] += 1.0;
        residual_sq += r.squaredNorm();
      }
    }
  }
  if (poses.NumValidFrames() == 0) {
    poses.status = PoseStatus::kNoValidFrame;
    poses.message = "no frame has " + std::to_string(options.min_markers) + " valid non-collinear markers";
    return poses;
  }
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d x = shape.col(i);
    inertia += x.squaredNorm() * Eigen::Matrix3d::Identity() - x * x.transpose();
  }
  double total = 0.0, constant_sq = 0.0;
  for (int i = 0; i < n; ++i) {
    const double c = residual_count[static_cast<std::size_t>(i)];
    total += c;
    if (c > 0.0) constant_sq += residual_sum.col(i).squaredNorm() / c;
  }
  if (total > 0.0) {
    const double sigma2 = std::max(0.0, residual_sq - constant_sq) / total * n / (3.0 * n - 6.0);
    poses.rotation_covariance_rad2 = sigma2 * inertia.inverse();
    poses.marker_noise_mm = std::sqrt(sigma2);
  }
  return poses;
}

}  // namespace fbm
