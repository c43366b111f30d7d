#pragma once
// How far one rigid cluster of markers turns relative to another over a capture: the test that
// tells a joint (a rotation about a point) from soft tissue or breathing that moves one part of a
// body part against the rest (a translation: chest-wall markers over the back), which distances
// alone cannot.
//
// In a reference frame (the first frame, from `reference_frame` on, with every marker of both
// clusters valid) each cluster has a reference shape. In every usable frame (all markers valid;
// at most `max_frames` spread evenly), the pose of the cluster with three or more markers is
// fitted (Kabsch, stats/rigid_fit.h), the other cluster's markers are mapped into its reference
// frame, and their rotation from their own reference shape is measured: by a Kabsch fit when it
// has three or more markers, by the angle its single marker-to-marker direction turns when it
// has two. The result is the 99th percentile of that angle over the frames, and the angle that
// measurement noise alone gives: sqrt(2) sigma (1 / r_A + 1 / r_B) in radians, r the RMS distance
// of a cluster's markers from their centroid, as one standard deviation.

#include <vector>

#include <Eigen/Geometry>

#include "fbm/core/trajectories.h"

namespace fbm {

// The frames the functions below use by default: at most this many, evenly spaced.
inline constexpr int kMotionFrames = 1000;

struct RelativeRotation {
  bool ok = false;             // false: neither cluster has 3 markers, or fewer than 20 usable frames
  double p99_deg = 0.0;        // 99th percentile of the relative rotation angle
  double noise_sd_deg = 0.0;   // what noise alone gives (one sd)
  int frames_used = 0;
  double radius_a_mm = 0.0, radius_b_mm = 0.0;  // RMS distance of each cluster's markers from its centroid

  bool operator==(const RelativeRotation&) const = default;  // every field, exactly
};

RelativeRotation ComputeRelativeRotation(const Trajectories& trajectories, const std::vector<int>& a,
                                         const std::vector<int>& b, double noise_sigma_mm, int reference_frame = 0,
                                         int max_frames = kMotionFrames);

// How far a single `marker` moves in the frame of `cluster` (three or more markers): in the
// reference frame (the first from `reference_frame` on with all of them valid) the marker has a
// position relative to the cluster's reference shape; in every usable frame (at most
// `max_frames`) the cluster's pose is fitted (Kabsch) and the marker mapped back into the
// reference frame. The result is the 99th percentile of its distance from its reference position
// (mm); NaN when the cluster has fewer than 3 markers or fewer than 20 frames are usable. A
// marker on the cluster's body part moves by its soft-tissue artefact; one across a joint by its
// distance from the joint times the joint's rotation.
double ComputeRelativeDisplacement(const Trajectories& trajectories, const std::vector<int>& cluster, int marker,
                                   int reference_frame = 0, int max_frames = kMotionFrames);

// The same mapping, measured about the marker's median position there (per coordinate) instead of
// its reference position: the 99th percentile of its distance from it (mm). Unlike the
// displacement it does not depend on where in a back-and-forth motion (breathing) the reference
// frame falls: a marker that slides by +-A about its place gives about A.
double ComputeRelativeSpread(const Trajectories& trajectories, const std::vector<int>& cluster, int marker,
                             int reference_frame = 0, int max_frames = kMotionFrames);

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
// ComputeRelativeRotation with the poses of the cluster it fits given (ComputeClusterPoses of `a`
// when it has three or more markers, else of `b`, with the same reference frame and max_frames):
// the same result, without a fit of that cluster per frame, when the poses start from the frame
// the direct computation starts from (the first from reference_frame on where all the markers of
// both are valid); otherwise computed directly.
RelativeRotation ComputeRelativeRotation(const Trajectories& trajectories, const ClusterPoses& posed, const std::vector<int>& a,
                                         const std::vector<int>& b, double noise_sigma_mm, int reference_frame = 0,
                                         int max_frames = kMotionFrames);
// ComputeRelativeSpread with the cluster's poses given (ComputeClusterPoses of the same cluster,
// reference frame and max_frames): the same value, without a fit per frame, when the marker is
// valid in the poses' reference frame (then that is the frame the direct computation starts
// from); otherwise computed directly.
double ComputeRelativeSpread(const Trajectories& trajectories, const ClusterPoses& posed, const std::vector<int>& cluster,
                             int marker, int reference_frame = 0, int max_frames = kMotionFrames);

// ComputeRelativeDisplacement with the cluster's poses given, in the same way: the same value.
double ComputeRelativeDisplacement(const Trajectories& trajectories, const ClusterPoses& posed,
                                   const std::vector<int>& cluster, int marker, int reference_frame = 0,
                                   int max_frames = kMotionFrames);

// The joint residual above with the posed cluster's poses given (the frames where every marker
// of `other` is valid count).
double ComputeJointResidual(const Trajectories& trajectories, const ClusterPoses& posed, const std::vector<int>& other);

}  // namespace fbm
