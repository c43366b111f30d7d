#pragma once
// `--method auto`: the body parts and their tree as one model of rigid parts and joints, every
// decision a comparison of two hypotheses on the capture's own data. It shares the paper's R^E
// (eqs. 1-3, for candidates only) and TDCB order (eq. 4, for the root and the group order).
//
//  1. Computed points: points that keep a distance to an earlier point within
//     `computed_max_range_mm` are model outputs (segment origins, joint centres), left out and
//     then given that point's group.
//  2. Noise: each marker's measurement noise sigma from its own trajectory (stats/marker_noise.h).
//  3. Parts: "one rigid body" against "two bodies", by the per-frame rigid-fit residuals of two
//     parts' union against those of each part, each marker's residual scaled by its noise plus
//     the soft-tissue term (structure/rigid_parts.h). Agglomeration merges while the pair of
//     lowest cost is one body.
//  4. Unassigned: a part of one marker seen in fewer than `min_valid_fraction` of the frames, or
//     with no known pair, claims no body part (ghosts, unlabelled fragments).
//  5. Tree: "joined at a joint" against "not joined", by the joint residual of two parts (the RMS
//     of the distances their markers keep from one point of the other's frame,
//     structure/joint_residual.h): adjacent parts leave soft tissue in it, parts with another
//     moving joint between them leave that joint's rotation times its lever arm. The tree is the
//     minimum spanning tree of these costs, rooted at the part of the TDCB peak marker P0, as the
//     paper roots it.
//  6. Axis markers: a marker of a part that is also one rigid body with a neighbouring part
//     (step 3's test, alone against that part) lies on their joint's axis (an epicondyle, a
//     malleolus). It is listed in the model's `axis_markers` and belongs to the part of the two
//     it fits better (the lower merge cost; `axis_assignment`).
// Group ids follow the TDCB order (a group's position is that of its first marker), markers in
// a group in TDCB order, so ids and orientation mean what they mean for the paper's method.
//
// What it cannot see: a joint that the capture does not move (its parts are one rigid body to
// within soft tissue), and a part whose only markers sit on its joint's axis.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fbm/core/fbm_model.h"
#include "fbm/stats/marker_noise.h"
#include "fbm/stats/pairwise_ranges.h"
#include "fbm/structure/rigid_parts.h"
#include "fbm/structure/tdcb.h"

namespace fbm {

// How a marker on a joint's axis (step 6) is assigned. kBestFit: to the part of the two whose
// rigid test it passes at the lower cost (the one it moves with more closely). kParent: to the
// parent of the two, the proximal part in a tree rooted at the head, as marker-set conventions
// count joint landmarks with the proximal bone.
enum class AxisAssignment { kBestFit, kParent };

struct AutoOptions {
  MarkerNoiseOptions noise;
  // The rigid-part test: the soft-tissue term and the frame percentile (structure/rigid_parts.h).
  RigidPartsOptions parts;
  // The soft-tissue term from the capture: 0 (the default) keeps parts.soft_tissue_mm; C > 0
  // finds the parts, measures their own soft tissue (the median over parts of the percentile of
  // their residual per degree of freedom, structure/rigid_parts.h), and where C times that is
  // below parts.soft_tissue_mm finds the parts again with tau (and its extremes) lowered to it.
  // Measured (experiment 08, 13 real trials, axis markers excluded): C = 2 mean ARI 0.823, 3
  // 0.866, off 0.874; experiment 04 (8 captures each, C = 2 against off): poor ROM 0.742 against
  // 0.582, gait only 0.510 against 0.377, dog gait 0.671 against 0.619, human ROM 0.813 against
  // 0.809. The real captures decide the default.
  double capture_soft_tissue_factor = 0.0;
  // Experiment 08 (13 real trials): best fit ARI 0.870 without the axis markers, 0.760 with
  // them; the parent 0.761 and 0.736: a marker near a joint (a heel, an ASIS) passes both tests
  // and the parent takes it from its own part.
  AxisAssignment axis_assignment = AxisAssignment::kBestFit;
  // A part of one marker valid in fewer than this share of the frames is unassigned; [0, 1].
  // 0.25: a ghost or an unlabelled fragment is seen for moments; a body part is not claimed on a
  // quarter of a capture by one marker.
  double min_valid_fraction = 0.25;
  // Computed points: two points whose distance stays within this over the capture (R^E, mm) are
  // not both measured: a camera system's noise (0.02-0.5 mm sd) moves any measured pair by more.
  // Of each set of points linked by such pairs, the first in file order stays (acquisition
  // software writes measured markers before its model outputs). A capture in which fewer than
  // max(3, 10 %) of the points are outside such pairs is noise-free (synthetic): nothing is
  // computed. 0: off.
  double computed_max_range_mm = 0.01;

  bool IsValid(std::string* error) const;
  nlohmann::json ToJson() const;
};

// Per point of `RE`, the point a computed point follows (see AutoOptions::computed_max_range_mm),
// -1 for a point that is not computed.
std::vector<int> FindComputedPoints(const AutoOptions& options, const Eigen::MatrixXd& RE);

// The joint cost of every pair of parts (step 5), mm; +infinity for pairs not among either's
// `candidates` nearest parts by R^E (the mean over one part's markers of their smallest R^E to
// the other). Both parts of three or more markers: the mean of the residuals with each as the
// frame. One of three or more: the other's markers in its frame. Neither: the smallest R^E
// between them over the range of its percentiles for a unit normal (an sd), for lack of a frame.
Eigen::MatrixXd JointCosts(const Trajectories& trajectories, const std::vector<std::vector<int>>& parts,
                           const Eigen::MatrixXd& distance_range, double range_sd_factor, int candidates,
                           int num_threads);

// Fills model->groups, root_group, unassigned, computed, axis_markers, marker_noise_mm and
// decisions from the ranges and the TDCB order of `trajectories`.
void InferAutoStructure(const AutoOptions& options, const PairwiseRangeOptions& range_options,
                        const Trajectories& trajectories, const PairwiseRanges& ranges, const TdcbResult& tdcb,
                        FbmModel* model);

}  // namespace fbm
