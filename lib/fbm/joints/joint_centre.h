#pragma once
// The centre of the joint between two body parts (issue 6, part 2).
//
// A joint centre is a point fixed in both segments. Two estimators:
//
// FitJointCentreScore (SCoRE, Ehrig et al. 2006): both groups have poses (segment_poses.h).
//   Unknowns c_parent (parent frame) and c_child (child frame), minimising
//     sum_t |world_from_parent(t) c_parent - world_from_child(t) c_child|^2
//   over the frames where both poses exist. Linear start: with R_t, p_t the child's pose in the
//   parent frame, c_parent = mean_t(R_t c_child + p_t) and c_child solves
//     M c_child = -sum_t (R_t - R_mean)^T (p_t - p_mean),   M = sum_t (R_t - R_mean)^T (R_t - R_mean).
//   Then Ceres (cost_functions/joint_gap_cost.h) with an optional robust loss, and the
//   covariance of (c_parent, c_child) from ceres::Covariance, scaled by the residual variance.
//   The eigenvalues of M tell how well the motion constrains each direction: a hinge leaves its
//   axis free (lambda_min ~ 0), but pose noise adds to every eigenvalue, so a noisy hinge looks
//   constrained: lambda_min is compared with what the poses' rotation noise alone gives
//   (min_weak_spread_ratio). `conditioning` = lambda_min / lambda_max of M.
//
// FitJointCentreSphere: one group has no pose (one or two markers). The centre is the point in
//   the frame of the group that has a pose at constant distance from each marker of the other
//   (one radius per marker): an algebraic (Kasa) start, then the geometric fit in Ceres
//   (cost_functions/sphere_cost.h). Bias: with noise sigma the geometric fit overestimates the
//   radius by about sigma^2 / r when the points cover the sphere well; on short arcs the centre
//   moves along the arc's mean direction and the error grows quickly as the arc shrinks
//   (experiment 02 measures it against SCoRE). The algebraic start is biased toward small spheres; it is only
//   a start. `conditioning` = smallest / largest eigenvalue of the pooled scatter of the points
//   (each marker's points about their mean). A planar arc leaves the direction normal to its
//   plane free, and a short cap leaves the radial direction weak; both are caught by comparing
//   the points' spread along the weakest direction with the noise (min_weak_spread_ratio).
//
// Hinges (issue 15, part 3): a motion that leaves one direction free is a rotation about one
//   axis, and with fit_hinges (the default) its result is that axis (status kHinge, usable):
//   SCoRE: the axis in the child frame is the eigenvector of M of least eigenvalue (R_t a = const
//     for every t: the least-squares axis of the relative rotations, as SARA's, Ehrig et al. 2007),
//     in the parent frame NearestRotation(R_mean) a; the centre is the point of the axis nearest
//     the midpoint of both groups' centroids (the child's origin and the parent's centroid in the
//     child frame, averaged over frames), the least-squares solution of the other two directions
//     shifted along the axis; every point of the axis is fixed in both segments, so the centre
//     is a joint point like any other and rms_gap_mm is the same minimum.
//   Sphere fits: a planar arc is a hinge when the points lie on circles about one axis: the axis
//     is the arc's normal (weak_direction), the circles' common centre comes from a geometric fit
//     in the plane (Ceres, the centre held in the plane), and the arc counts as a hinge when the
//     circles explain most of the points' spread in the plane (min_hinge_explained) and 95 % of
//     the points lie within max_hinge_circle_ratio x their radial noise of their circle;
//     otherwise (a short cap of a sphere, a 2-D patch on it, a cloud within noise) it stays
//     kDegenerate with the reason. radii_mm are then the circles'.
//   Intervals: a moving-block bootstrap over the fit's frames (blocks of n / 20 frames, at least
//   10, so the motion's correlation over seconds is kept; hinge_bootstrap replicates, fixed seed):
//   axis_ci_deg is the 95th percentile of the angle between a replicate's axis and the estimate,
//   and covariance_*_mm2 the replicates' covariance of the centre (SCoRE; the sphere hinge keeps
//   Ceres' covariance of the in-plane centre, the bootstrap gives its axis interval).
//   fit_hinges = false gives kDegenerate with no axis, the behaviour before.
//
// Degenerate motion is an outcome, not an error: too few common frames, too little rotation,
// a planar arc that is no hinge (or any hinge with fit_hinges off) set a status with a message;
// the numbers computed up to that point stay in the result for inspection, but IsUsable() is false.

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <ceres/solver.h>
#include <Eigen/Core>

#include "fbm/core/trajectories.h"
#include "fbm/joints/segment_poses.h"

namespace fbm {

struct JointCentreOptions {
  ceres::Solver::Options solver;  // defaults set in the constructor: dense QR, 50 iterations, silent
  // Scale of a Huber loss on each frame's joint gap (mm); 0 = plain least squares (SCoRE as
  // published). A few mm keeps frames with a bad pose (swapped or ghost marker) from dominating.
  double robust_loss_mm = 0.0;
  // Frames both estimates need; fewer gives kTooFewFrames. 20: a few tenths of a second.
  int min_frames = 20;
  // Below this range of motion (deg, rom_deg below) the centre is not determined: kNoMotion.
  // 2 deg: at 1 mm noise and 100 mm lever arms the error then exceeds the segment sizes.
  double min_rom_deg = 2.0;
  // Below this conditioning the least-constrained direction is unidentified (kDegenerate): the
  // hard limit for noise-free hinges, which give 1e-8 and less.
  double min_conditioning = 1e-3;
  // The spread of the motion along the weakest direction over the spread that noise alone gives
  // there must exceed this, else kDegenerate (noise makes a hinge look like a ball joint).
  // Both are the least signal-to-noise ratio over directions w: sqrt of the smallest generalised
  // eigenvalue of (signal, noise). SCoRE: signal M / N, noise tr(C) I - C, C the summed rotation
  // covariances of the two poses (segment_poses.h) in the child frame (rotation noise d adds
  // E[[d]x^T [d]x] to M / N). Sphere fits: signal the pooled scatter of the points per point,
  // noise the points' mean noise covariance (marker noise sigma^2 (1 + 1/n) I plus
  // [p]x C [p]x^T from the posed group's rotation noise; the fit's RMS residual, isotropic, when
  // the poses carry no estimate; floored at 0.1 mm). Pure noise gives about 1. 1.5: experiment 02
  // keeps ball joints moved through 5 deg (1 mm noise) and rejects the hinges of the synthetic
  // bodies. weak_direction is then the direction that attains the minimum. When even the largest
  // ratio is below this, the two groups do not move relative to each other beyond noise
  // (kNoMotion: two groups of one body part).
  double min_weak_spread_ratio = 1.5;
  bool compute_covariance = true;
  // Hinges: see above. max_hinge_circle_ratio: the 95th percentile of a planar arc's absolute
  // distance from its circles, each point's in units of its noise along its radius (the noise
  // model above, at least the points' spread along the axis), at most this. 3: Gaussian noise
  // gives 1.96; a 2-D patch on a sphere gives its width in noise units.
  bool fit_hinges = true;
  int hinge_bootstrap = 200;  // replicates for the axis interval; 0 = none
  double max_hinge_circle_ratio = 3.0;
  // ... and the circles must explain at least this share of the points' variance in the plane
  // (1 - residual / in-plane spread, each marker about its mean): an arc of tens of degrees gives
  // 0.99 and more, a cloud within a few noise widths (table A's one marker at 5 deg, whose
  // radial noise is 4 mm from the posed group's rotation noise at a 300 mm lever) about 0.6.
  double min_hinge_explained = 0.9;
  std::uint64_t bootstrap_seed = 1;

  JointCentreOptions();
  bool IsValid(std::string* error) const;
};

enum class JointMethod { kScore, kSphereInParent, kSphereInChild };
const char* JointMethodName(JointMethod method);

enum class JointStatus { kOk, kHinge, kNoPose, kTooFewFrames, kNoMotion, kDegenerate, kSolverFailed };
const char* JointStatusName(JointStatus status);

struct JointCentre {
  JointMethod method = JointMethod::kScore;
  JointStatus status = JointStatus::kOk;
  std::string message;  // the reason when not usable; notes (e.g. no covariance) otherwise

  // The centre in each segment frame, mm; NaN where the method does not define it (the frame of
  // a group without a pose).
  Eigen::Vector3d centre_in_parent = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  Eigen::Vector3d centre_in_child = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  // Per frame: the centre in the world (mm; the midpoint of both frames' images where both exist),
  // and whether it exists.
  std::vector<Eigen::Vector3d> world_mm;
  std::vector<char> world_valid;

  double rms_gap_mm = std::numeric_limits<double>::quiet_NaN();  // SCoRE: RMS distance between the two images;
                                                                 // sphere: RMS radial residual
  double rom_deg = 0.0;       // largest angle of the relative orientation (SCoRE) or of a marker's
                              // direction from the centre (sphere) from its mean, deg
  double conditioning = 0.0;  // see above, in [0, 1]
  double weak_spread_ratio = 0.0;  // see min_weak_spread_ratio; infinite for SCoRE when the poses carry no noise estimate
  Eigen::Vector3d weak_direction = Eigen::Vector3d::Zero();  // least-constrained direction, solving frame
  int frames_used = 0;
  std::vector<double> radii_mm;  // sphere fits: one per marker (a hinge: the circle's, from the axis)

  // Hinges: the axis (unit) in each frame where it is fixed; NaN where not defined (not a hinge,
  // or the frame of a group without a pose), and its 95 % bootstrap interval, deg.
  Eigen::Vector3d axis_in_parent = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  Eigen::Vector3d axis_in_child = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  double axis_ci_deg = std::numeric_limits<double>::quiet_NaN();

  bool has_covariance = false;
  Eigen::Matrix3d covariance_parent_mm2 = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d covariance_child_mm2 = Eigen::Matrix3d::Zero();

  ceres::Solver::Summary summary;

  // A hinge is usable: its centre is a point fixed in both segments, its axis the rest.
  bool IsUsable() const { return status == JointStatus::kOk || status == JointStatus::kHinge; }
  bool IsHinge() const { return status == JointStatus::kHinge; }
};

JointCentre FitJointCentreScore(const JointCentreOptions& options, const SegmentPoses& parent, const SegmentPoses& child);

// `posed` has a pose; `markers` (indices into trajectories) belong to the other group.
// child_is_posed selects kSphereInChild (the centre is then fixed in the child frame).
JointCentre FitJointCentreSphere(const JointCentreOptions& options, const SegmentPoses& posed,
                                 const Trajectories& trajectories, const std::vector<int>& markers,
                                 bool child_is_posed);

// The right estimator for two groups: SCoRE when both have poses, a sphere fit when one has,
// kNoPose when neither has.
JointCentre FitJointCentre(const JointCentreOptions& options, const SegmentPoses& parent, const SegmentPoses& child,
                           const Trajectories& trajectories);

}  // namespace fbm
