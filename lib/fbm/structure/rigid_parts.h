#pragma once
// Body parts as rigid bodies: the model `--method auto` decides parts with.
//
// Every marker i rides on one rigid part: in frame t its position is the part's pose applied to
// the marker's place on the part, plus an error of variance v_i = sigma_i^2 + tau^2 per
// coordinate, sigma_i the marker's measurement noise (stats/marker_noise.h) and tau the soft
// tissue that moves a skin marker against its bone. A part's fit in one frame is the weighted
// least-squares rigid fit (Kabsch, weights 1 / v_i) of its place-shape to the markers seen in
// that frame; its shape is a generalised Procrustes mean over the frames. The weighted residual
// sum of squares RSS_t of a fit has dof(n) degrees of freedom for n markers seen: 3n - 6 for
// n >= 3, 1 for two markers (their distance), 0 for one.
//
// Two parts A and B are one rigid body or two. In each frame where both are seen, the union's
// fit leaves the extra residual
//   z_t = (RSS_t(A u B) - RSS_t(A) - RSS_t(B)) / (dof(n_A + n_B) - dof(n_A) - dof(n_B)),
// about 1 per degree of freedom when they are one body (each term's error is within v_i), and the
// square of the lever arm times the joint's rotation over v when a joint moves between them. The
// merge cost is a high percentile of z_t over the frames (a joint that moves in a tenth of the
// capture still shows); A and B are one body when it is at most 1.
//
// The parts are found by agglomeration: every marker starts as a part, and the pair of parts of
// lowest cost merges while that cost is at most 1. Candidate pairs are those linked by a marker
// pair among each marker's nearest in R^E; a merged part is tested against the parts either of
// its halves could merge with.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "fbm/core/trajectories.h"
#include "fbm/structure/joint_residual.h"

namespace fbm {

struct RigidPartsOptions {
  // tau, mm per coordinate: the soft-tissue displacement of a skin marker against its bone that
  // the frame percentile below reaches. 8 mm: skin markers move 10-30 mm against the femur at the
  // extremes of a movement and under 10 mm elsewhere (Leardini et al. 2005, Gait & Posture 21); on
  // the 13 real labelled trials (experiment 08) 8 mm leaves the fewest parts split or joined.
  double soft_tissue_mm = 8.0;
  // The percentile of z_t over the frames that decides, in (0, 100]. 90: a joint that moves in a
  // tenth of the capture separates its parts; single bursts (a swap, a spike) stay above it.
  double frame_percentile = 90.0;
  // Soft tissue at its extremes, mm: A and B are one body only if, besides, the 99th percentile
  // of z_t is at most (soft_tissue_extreme_mm / soft_tissue_mm)^2. 20 mm: the middle of the 10-30
  // mm skin markers reach at the extremes of a movement (Leardini et al. 2005). A joint exercised
  // in fewer frames than the percentile above leaves (a range-of-motion trial moves each joint in
  // turn) shows here. Experiment 08: mean ARI 0.874 against 0.882 without it, edge F1 0.842
  // against 0.827; experiment 04's human ROM 0.79 against 0.75. 0: off.
  double soft_tissue_extreme_mm = 20.0;
  // Frames of the capture the fits use, evenly spaced; >= 20. 500: the 90th percentile then has
  // 50 frames above it; on the 13 real labelled trials 1 000 frames decide the same parts.
  int max_frames = 500;
  // Each marker's nearest markers in R^E that make candidate pairs; >= 1. A marker's own part
  // holds its nearest markers; 8 covers the parts of real marker sets (2-6 markers) with room.
  int candidates = 8;
  // Threads (0: all cores); the parts do not depend on it.
  int num_threads = 0;

  bool IsValid(std::string* error) const;
};

// The frame grid and the weights of one capture, and the fits of parts on them.
class RigidPartModel {
 public:
  // sigma_mm: per marker of `trajectories`, NaN for unknown (then the median of the known ones).
  RigidPartModel(const RigidPartsOptions& options, const Trajectories& trajectories, const std::vector<double>& sigma_mm);

  struct Fit {
    std::vector<double> rss;  // per grid frame, weighted residual sum of squares (0 with < 2 markers seen)
    std::vector<int> seen;    // per grid frame, markers of the part seen
  };
  Fit FitPart(const std::vector<int>& markers) const;
  // The merge cost of A and B (see above), from the fits of A, B and A u B; +infinity when they
  // are seen together in fewer than 20 grid frames.
  double MergeCost(const Fit& a, const Fit& b, const Fit& ab) const;
  double MergeCost(const std::vector<int>& a, const std::vector<int>& b) const;

  const std::vector<int>& frames() const { return frames_; }
  double variance(int marker) const { return variance_[marker]; }  // sigma^2 + tau^2, mm^2

 private:
  RigidPartsOptions options_;
  std::vector<int> frames_;
  std::vector<double> variance_;
  std::vector<Eigen::Vector3d> grid_;  // marker m's position in grid frame k at m * frames + k
  std::vector<std::uint8_t> seen_;     // valid there
};

struct RigidPartsResult {
  std::vector<std::vector<int>> parts;  // marker indices, each part's in increasing order
  std::vector<double> merge_costs;      // the cost of every merge made, in merge order
};

// The capture's own soft tissue: per part of three or more markers, the given percentile over
// frames of its residual per degree of freedom (mm, as an RMS per coordinate); the median over
// the parts. NaN without such parts.
double WithinPartLevelMm(const RigidPartModel& model, const std::vector<std::vector<int>>& parts, double percentile);

// The parts of `markers` (indices into trajectories) by the agglomeration above. `distance_range`:
// R^E of every marker pair (NaN: unknown), for the candidates.
RigidPartsResult ComputeRigidParts(const RigidPartsOptions& options, const RigidPartModel& model,
                                   const Eigen::MatrixXd& distance_range, const std::vector<int>& markers);

}  // namespace fbm
