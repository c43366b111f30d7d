#pragma once
// Top-down / centre-to-boundary (TDCB) marker order, step 1 of the seed paper.
//
//  1. The most static frame: among frames n >= 1 where every marker is valid in n and n - 1, the
//     one with the smallest sum of gradient norms sum_k |P_k(n) - P_k(n-1)|. Fallback when no
//     frame has every marker: the frames with the most valid markers, the smallest mean gradient
//     norm among them; a marker missing there takes its position at its nearest valid frame in
//     time (reported in `note`).
//  2. PCA of the marker positions in that frame: centroid c and first principal axis e1.
//     Which end of e1 is the top: e1 points up (e1 . up > 0) unless e1 is within 10 degrees of
//     horizontal (|e1 . up| < sin 10 deg, a quadruped or a lying body); then the end nearer the
//     highest marker along `up` is the top.
//  3. P0, the peak marker: the largest projection on e1 (or `root_marker` when set).
//  4. Eq. (4): D^TD_k = |e1 . (P0 - P_k)|, the distance from P0 along the principal axis, and
//     D^CB_k = |(P_k - c) - ((P_k - c) . e1) e1|, the distance from the principal axis.
//     (Our reading of eq. (4): top-down along PC1 from the peak, centre-to-boundary away from
//     the PC1 axis through the centroid.)
//  5. `num_buckets` equal-width buckets over [min D^TD, max D^TD]; the order is by bucket, then
//     by D^CB inside a bucket, then by marker index.

#include <string>
#include <string_view>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "fbm/core/trajectories.h"

namespace fbm {

enum class Axis { kX, kY, kZ };
std::string_view AxisName(Axis axis);
std::optional<Axis> ParseAxis(std::string_view name);
Eigen::Vector3d AxisVector(Axis axis);  // the unit vector of +axis

struct TdcbOptions {
  // The lab's vertical axis. Vicon, Qualisys and most C3D files are z-up; OpenSim TRC files
  // are y-up (the CLI picks the default by file format).
  Axis up = Axis::kZ;
  // Any unit vector as the vertical (a detected one, structure/vertical.h); overrides `up`.
  std::optional<Eigen::Vector3d> up_direction;
  // Marker index to use as P0 instead of the peak; -1: the peak.
  int root_marker = -1;
  // Equal-width D^TD buckets; the paper's 10. >= 1.
  int num_buckets = 10;
  // Threads for the most-static-frame search; 0: all cores. The result does not depend on it.
  int num_threads = 0;

  bool IsValid(std::string* error) const;
};

struct TdcbResult {
  std::vector<int> order;  // marker indices, TDCB order
  std::vector<double> d_td, d_cb;  // per marker (index = marker), mm
  std::vector<int> bucket;         // per marker
  int peak_marker = 0;             // P0
  int static_frame = 0;
  bool static_frame_complete = true;  // every marker valid there
  Eigen::Vector3d principal_axis = Eigen::Vector3d::UnitZ();  // e1, pointing to the top
  Eigen::Vector3d up_used = Eigen::Vector3d::UnitZ();         // the vertical used
  std::string note;
};

// Needs at least one marker, and each marker valid in at least one frame (FBM_CHECK: the
// pipeline refuses never-seen markers before).
TdcbResult ComputeTdcbOrder(const TdcbOptions& options, const Trajectories& trajectories);

}  // namespace fbm
