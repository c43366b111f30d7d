#pragma once
// How well one joint explains how two rigid clusters of markers move against each other: the
// tree test of `--method auto` (structure/auto_inference.h). Distances alone cannot tell parts
// that meet at a joint from parts with another moving joint between them; the joint residual
// can.

#include <vector>

#include <Eigen/Geometry>

#include "fbm/core/trajectories.h"

namespace fbm {

// The frames the functions below use by default: at most this many, evenly spaced.
inline constexpr int kMotionFrames = 1000;

// How well one joint explains how two clusters move against each other: the markers of one are
// mapped into the reference frame of the other (`a` when it has three or more markers, else `b`;
// a Kabsch fit per usable frame, at most `max_frames`), and the point of that frame from which
// each mapped marker keeps its own constant distance is fitted (stats/sphere_fit.h, the
// geometric fit of concentric spheres). The result is the RMS of the radial residuals (mm). Two
// parts that meet at a joint (a ball joint, or a hinge: its circles lie on such spheres about any
// point of its axis) leave soft tissue and noise in it; parts with another moving joint between
// them also leave that joint's rotation times its lever arm. Two parts that do not turn against
// each other fit any point: their residual is their relative translation's, small too. NaN when
// neither cluster has three markers, the other has none, or fewer than 20 frames are usable.
// The residual does not depend on which frame is the reference (a fixed rigid motion of all
// mapped points), so the poses of a cluster can be computed once for all its pairs.
double ComputeJointResidual(const Trajectories& trajectories, const std::vector<int>& a, const std::vector<int>& b,
                            int reference_frame = 0, int max_frames = kMotionFrames);

// The poses of a cluster of three or more markers: the frames of the evenly spaced grid of about
// `max_frames` (every N / max_frames-th frame from 0) where all its markers are valid, and in
// each the transform from world to its reference frame (the first frame from `reference_frame`
// on with all of them valid). Empty for fewer than three markers. The frames are fitted on
// `num_threads` threads (0: all cores), each on its own: the poses do not depend on it.
struct ClusterPoses {
  std::vector<int> frames;
  std::vector<Eigen::Isometry3d> reference_from_world;
  int reference_frame = -1;  // the frame whose shape the fits start from; -1: none
  int max_frames = 0;
};
ClusterPoses ComputeClusterPoses(const Trajectories& trajectories, const std::vector<int>& cluster, int reference_frame = 0,
                                 int max_frames = kMotionFrames, int num_threads = 1);
// The joint residual above with the posed cluster's poses given (the frames where every marker
// of `other` is valid count).
double ComputeJointResidual(const Trajectories& trajectories, const ClusterPoses& posed, const std::vector<int>& other);

}  // namespace fbm
