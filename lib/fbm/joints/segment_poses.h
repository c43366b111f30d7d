#pragma once
// Segment poses (issue 6, part 1): per frame, the rigid transform that carries a group's
// reference shape onto its valid markers.
//
// The segment frame of a group is fixed by its reference shape: the origin at the shape's
// centroid, the axes those of the world at the reference frame. Per frame the pose
// world_from_segment is the Kabsch fit (rigid_fit.h) from the reference positions of the valid
// markers to their measured positions; the fit's RMS error is kept per frame. A frame is missing
// when fewer than `min_markers` markers are valid or when the valid ones are (nearly) collinear.
//
// Reference shape:
//   kMostStaticFrame  the group's markers at one frame: the given frame (the model's most static
//                     frame) if all are valid there, else the complete frame nearest to it;
//   kMeanShape        the least-squares mean shape (generalised Procrustes): start from the
//                     frame above, fit every complete frame to it, average, repeat.
// A group with fewer than `min_markers` markers has no pose (status kTooFewMarkers); joint
// centres of such groups are found by the sphere fit of joint_centre.h.

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "fbm/core/trajectories.h"

namespace fbm {

enum class ReferenceShape { kMostStaticFrame, kMeanShape };

struct SegmentPosesOptions {
  ReferenceShape reference = ReferenceShape::kMostStaticFrame;
  // Markers needed for a pose; 3 is the least that fixes a rotation. Valid range >= 3.
  int min_markers = 3;
  // Spread of the valid markers off a line below which a frame is missing (rigid_fit.h), mm.
  // 5 mm: markers closer than that to a line give rotations about it dominated by noise.
  double min_spread_mm = 5.0;
  // Generalised Procrustes rounds for kMeanShape; the mean moves < 1e-6 mm after 3 on captures here.
  int mean_shape_iterations = 5;

  bool IsValid(std::string* error) const;
};

enum class PoseStatus { kOk, kTooFewMarkers, kCollinear, kNoCompleteFrame, kNoValidFrame };
const char* PoseStatusName(PoseStatus status);

struct SegmentPoses {
  std::vector<int> markers;              // trajectory indices, in the order of the shape's columns
  Eigen::Matrix3Xd marker_in_segment;    // reference shape, 3 x #markers, mm, centroid at 0
  int reference_frame = -1;              // the frame the shape (or the mean's start) was taken from
  std::vector<Eigen::Isometry3d> world_from_segment;  // per frame; identity where missing
  std::vector<char> valid;               // per frame
  std::vector<double> rms_mm;            // per frame; NaN where missing
  // Noise of the per-frame pose, from the fits' residuals: sigma^2, the marker noise per
  // coordinate, is the spread of the residuals (segment frame, complete frames) about their
  // per-marker means (the reference shape's own error, left out) times n / (3n - 6); the
  // first-order covariance of the Kabsch rotation (as a rotation vector, segment frame, rad^2) is
  // sigma^2 S^-1 with S = sum_i (|x_i|^2 I - x_i x_i^T) of the reference shape. NaN without
  // complete frames. Joint fits use them to tell motion from noise.
  double marker_noise_mm = std::numeric_limits<double>::quiet_NaN();
  Eigen::Matrix3d rotation_covariance_rad2 = Eigen::Matrix3d::Constant(std::numeric_limits<double>::quiet_NaN());
  double RotationNoiseRad() const { return std::sqrt(rotation_covariance_rad2.trace() / 3.0); }  // RMS over axes
  PoseStatus status = PoseStatus::kOk;
  std::string message;                   // why not usable, "" when kOk

  bool IsUsable() const { return status == PoseStatus::kOk; }
  int NumValidFrames() const;
  double MedianRmsMm() const;  // over valid frames; NaN if none
};

// markers: indices into `trajectories`; preferred_frame: 0-based, clamped into range.
SegmentPoses ComputeSegmentPoses(const SegmentPosesOptions& options, const Trajectories& trajectories,
                                 const std::vector<int>& markers, int preferred_frame);

}  // namespace fbm
