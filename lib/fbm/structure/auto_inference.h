#pragma once
// `--method auto`: the body parts and their tree without a tuning parameter. It shares the
// paper's pairwise ranges (R^E, R^c, eqs. 1-3) and TDCB order (eq. 4), and replaces the three
// steps the paper tunes by hand with s:
//
//  0. Computed points: points that keep a distance to an earlier point within
//     `computed_max_range_mm` are model outputs, left out and then given that point's group.
//  1. Noise: each marker's measurement noise sigma from its own trajectory
//     (stats/marker_noise.h). A rigid pair's distance then varies with sd sqrt(sa^2 + sb^2), so
//     its R^E (a P_lo..P_hi range) should be about 2 z sqrt(sa^2 + sb^2), z the normal quantile
//     of P_hi: the pair's noise floor.
//  2. Thresholds: a Gaussian mixture (BIC) of log R^E over the known pairs, the crossing of the
//     densities of its two lowest components (eq. 5 at s = 1, in the log domain). R^E of rigid
//     pairs spans noise to soft-tissue artefact, of jointed pairs tens to hundreds of mm: a
//     multiplicative scale, which the log makes additive. A pair's own limit is the larger of
//     that threshold and `noise_floor_factor` times its noise floor, so a noisy marker is not
//     split off its body part. The same for R^c when `use_coherence`.
//     With `local_scale`, a pair's limit is also at least the sum of its markers' smallest R^E
//     to any marker (each marker's own deformation scale).
//  3. Clustering: the dissimilarity of a pair is its R^E over its limit (with R^c: the larger
//     of the two ratios), in the log domain; complete-linkage agglomeration merges clusters while
//     every log ratio between them is <= 0 (structure/linkage_clusters.h; average linkage, the
//     mean log ratio, is an option), then pieces of one body part are joined by how they turn
//     and move against each other (`rejoin_pieces`; a two-marker piece that slides without
//     turning, `slide_min_noise`). Every pair between two clusters counts,
//     instead of each marker against the first marker of its group only.
//  4. Unassigned: a marker alone in its cluster that is seen in fewer than
//     `min_valid_fraction` of the frames, or has no known pair, claims no body part: it goes to
//     the model's `unassigned` list (ghosts, unlabelled fragments).
//  5. Parents: the minimum spanning tree of the groups weighted by how near they are on average
//     (each marker's smallest R^E to the other group, with the votes' spatial tie-break; adjacent
//     parts have markers near their joint, whose distance hardly changes), rooted at the group
//     of the TDCB peak marker P0 as the paper roots it; or the paper's voting, or the tree by
//     the smallest R^E.
//  5b. Joints: each link checked by its joint residual (relative_rotation.h): a group takes the
//     group outside its subtree whose joint explains its motion best (`joint_relink`).
//  6. Axis markers: markers on a joint's axis move to the proximal part (`axis_markers`).
// Group ids follow the TDCB order (a group's position is that of its first marker), markers in
// a group in TDCB order, so ids and orientation mean what they mean for the paper's method.

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "fbm/core/fbm_model.h"
#include "fbm/gmm/mixture_fit.h"
#include "fbm/stats/marker_noise.h"
#include "fbm/stats/pairwise_ranges.h"
#include "fbm/structure/linkage_clusters.h"
#include "fbm/structure/range_threshold.h"
#include "fbm/structure/relative_rotation.h"
#include "fbm/structure/tdcb.h"

namespace fbm {

enum class AutoClustering { kLinkage, kScan };  // kScan: the paper's first-marker scan
// kVotes: the paper's votes (each group, in reverse TDCB order, takes the group most of its
// markers are nearest to). kSpanningTree: the minimum spanning tree of the groups weighted by
// their smallest R^E between markers. kNearestTree: the minimum spanning tree weighted by how
// near the two groups are on average: per group, the mean over its markers of each one's
// smallest R^E to the other group, averaged over the two groups (see NearestMeanWeights).
enum class ParentRule { kSpanningTree, kVotes, kNearestTree };
std::string_view ParentRuleName(ParentRule rule);  // "spanning_tree", "votes", "nearest_tree"

// The weights of kNearestTree: w(g, h) = (n(g, h) + n(h, g)) / 2, n(g, h) the mean over the
// markers of g of their smallest `range` to a marker of h (markers with no known range to h
// skipped); infinite when no marker of one group has a known range to the other. Symmetric, with no
// order among the groups: every marker of both groups counts, unlike the votes, which are cast
// in TDCB order and let a group's nearest marker decide alone.
Eigen::MatrixXd NearestMeanWeights(const std::vector<std::vector<int>>& groups, const Eigen::MatrixXd& range);
// Markers on a joint's axis (an epicondyle, a malleolus) keep their distance to both parts the
// joint links, so they are rigid with both and the clustering's choice between the two is noise.
// kOff: left as clustered. kAccepted: a marker of a group whose parent group would accept it
// (its mean dissimilarity to the parent's markers, allowance included, at most the cut) moves to
// the parent. kRigid: the same with the strict rigid limit (no allowance). kBetter: accepted,
// and fitting the parent at least as well as its own group (mean dissimilarity). Anatomical joint
// landmarks are prominences of the proximal bone's distal end (femoral and humeral epicondyles,
// malleoli, styloid processes), and marker-set conventions (Plug-in-Gait) count them with the
// proximal segment, which in an FBM rooted at the head is the parent.
// kEvery: the parent accepts it as complete linkage would, within its limit of every marker.
// kRigidEvery: within the strict rigid limit (noise floor and mixture, no allowance) of every
// marker of the parent: a marker on the axis of a joint that moves, which soft tissue does not
// move off it (with soft tissue no marker passes and nothing moves).
// kBridge: kEvery, and the marker is its group's bridge to the parent: its largest R^E to the
// parent's markers is smaller than the smallest R^E of any other marker of its group to them. A
// marker on the joint keeps its distance to the parent while the rest of its group turns about
// the joint; soft tissue decides which of the two it fits better (kBetter), not this.
enum class AxisMarkerRule { kOff, kAccepted, kRigid, kBetter, kEvery, kRigidEvery, kBridge };
// "off", "accepted", "rigid", "better", "every", "rigid-every", "bridge"
std::string_view AxisMarkerRuleName(AxisMarkerRule rule);

struct AutoOptions {
  MarkerNoiseOptions noise;
  // Mixture of the thresholds; log values by default (see 2. above). Its EM is accelerated
  // (SQUAREM) and runs on 1 000 equal-count bins above 1 000 pairs (issue 11): the same fixed
  // points as plain EM, 15x faster on 7 000 pairs, where the plain EM to 1e-6 on up to 8 000
  // points was half of `fbm infer`'s time; experiment 04 (README, step 2) found the same models.
  // UsePlainEm() gives the EM of before (plain steps, bins above 8 000 values).
  static constexpr int kFastEmBins = 1000;
  MixtureFitOptions gmm = [] {
    MixtureFitOptions g;
    g.transform = MixtureTransform::kLog;
    g.em.acceleration = EmAcceleration::kSquarem;
    g.em.max_support_points = kFastEmBins;
    return g;
  }();
  // auto's mixture EM until 2026-12-17: plain EM steps, bins above 8 000 values.
  void UsePlainEm() {
    gmm.em.acceleration = EmAcceleration::kNone;
    gmm.em.max_support_points = EmOptions{}.max_support_points;
  }
  // Judge pairs by R^c too (a pair is as far apart as the worse of its two ratios).
  bool use_coherence = false;
  // A pair's limit is at least this many times its noise floor; 0: the mixture's threshold only.
  // 1.25: a quarter above what white noise alone gives, for the sampling spread of the outer
  // percentiles and of the noise estimates; it matters for markers noisier than the rest.
  double noise_floor_factor = 1.25;
  // Deformation allowance: a pair's limit is at least this share of the median R^E of all known
  // pairs. Soft tissue (STA, breathing) and joint motion both grow with how far the joints move,
  // and the median R^E, dominated by pairs across joints, measures that; 0: off. 0.08: skin
  // markers move 10-30 mm over bones (Leardini et al. 2005) while markers across a joint
  // change their distance by hundreds of mm over a full range of motion. See README for the
  // measurements behind it, the ablation and its failure on other captures.
  double deformation_allowance = 0.08;
  // Local scale (self-tuning, as Zelnik-Manor and Perona's local scaling): each marker's own
  // scale is its smallest R^E to any other marker, the deformation its best partner shows
  // against it, and a pair's limit is at least the sum of both markers' scales. A skin marker
  // whose nearest partner on its body part moves by d against it is allowed d against the other
  // markers of that part, however its body's size compares with the soft tissue's; rigid markers
  // (scale at the noise floor) keep the limits above. Complete linkage still needs every pair
  // between two clusters within its limit, and a marker far from every other (a ghost) is
  // allowed its large scale only against markers that are themselves near something. false:
  // the global limits alone (the default before issue 10's fourth session).
  bool local_scale = true;
  // Rigid cores: clusters of two or more markers that are rigid at the noise edge (the limits
  // without the deformation allowance) are separate rigid bodies and never merge with each other;
  // the allowance only lets markers that have no rigid partner (soft-tissue markers, each
  // moving on its own) join a cluster.
  bool rigid_cores = true;
  // Two rigid cores whose markers are within the allowance of each other may still merge when
  // one does not turn relative to the other (structure/relative_rotation.h): the 99th
  // percentile of the relative rotation is below the larger of `min_rotation_deg` and 3 noise
  // sd. Parts of one body part that slide against each other (breathing, skin) do not rotate;
  // a joint does. 0: never merge cores.
  double min_rotation_deg = 3.0;
  AutoClustering clustering = AutoClustering::kLinkage;
  // Complete linkage by default: a marker joins a cluster only when it is within its limit of
  // every member (a marker near a joint is rigid with both sides, the others on its side are
  // not with the far side); experiment 04: paired +0.013 to +0.041 ARI and up to +0.064 edge F1
  // over average linkage on 8 of 13 conditions, -0.024 on the dense human.
  Linkage linkage = Linkage::kComplete;
  // Link on log ratios (geometric mean of the ratios) or on the ratios themselves.
  bool log_linkage = true;
  // Two clusters do not merge when more than this share of the pairs between them is above its
  // limit (structure/linkage_clusters.h); 1: average linkage alone decides.
  double max_share_above = 1.0;
  // Pieces of one body part that the linkage left apart are joined: clusters of three or more
  // markers that are close on average and do not turn against each other beyond what the
  // deformation allowance explains (allowance / mean RMS radius), and pieces of one or two
  // markers that move in such a cluster's frame by no more than the allowance
  // (structure/relative_rotation.h). Complete linkage splits body parts with many skin markers
  // (each moves on its own, so some pair of a large part exceeds any limit); this joins them.
  bool rejoin_pieces = true;
  // A rigid piece of two markers (a core of its own, so never joined above) joins the large
  // cluster it is nearest to on average, whatever its mean ratio, when it slides in that
  // cluster's frame without turning: its marker-to-marker direction turns by no more than the
  // bound of the rotation test, each marker spreads about its median place there
  // (structure/relative_rotation.h) by no more than the allowance, and one by more than
  // `slide_min_noise` noise sd, so that a part that does not move against the cluster at all
  // (a joint the capture does not use) stays apart: 8 is twice the 99th percentile that noise
  // alone gives (3.37 sd of a marker's 3-D noise, times 1.2 for the cluster's pose). Joints turn;
  // breathing moves the chest wall over the back without turning it. In experiment 04 (50
  // captures per condition, paired) poor ROM's ARI +0.070 [+0.064, +0.074], every other condition
  // level (README, step 5). 0: off.
  double slide_min_noise = 8.0;
  // Off by default: in experiment 04 moving single markers to the cluster they fit best on
  // average lowered the ARI on Plug-in-Gait-like bodies (markers on joint axes fit both sides).
  bool refine = false;
  // The nearest-mean spanning tree by default since issue 10's fifth session (experiment 04,
  // paired against the votes: see README, step 7); before it the votes, which beat the smallest-
  // R^E spanning tree on 8 of 10 conditions (that tree wins on quadrupeds).
  ParentRule parents = ParentRule::kNearestTree;
  // Each link checked by its joint (step 5b): adjacent body parts meet at a joint, a point fixed
  // in both, so the markers of one, seen in the frame of the other, keep their distances to it
  // (structure/relative_rotation.h, ComputeJointResidual). Parts with another moving joint
  // between them do not: the joint between leaves its rotation times its lever arm. A group whose
  // parent's joint residual is above that of another group outside its own subtree takes that
  // group as its parent (in breadth-first order from the root). R^E alone cannot tell them apart
  // when the joints move little: on a poor range of motion a thigh's smallest R^E to the back of
  // the thorax is below its R^E to the pelvis. Links between two groups of fewer than three
  // markers have no residual and stay. false: the tree of `parents` alone.
  bool joint_relink = true;
  // The relink weighs only links whose two groups turn against each other (issue 10, ninth
  // session): two parts that do not turn (the P99 of their relative rotation within
  // max(min_rotation_deg, 3 noise sd), structure/relative_rotation.h) fit any pivot, so their
  // joint residual is only their relative translation and says nothing about a joint. With
  // this, a group that does not turn against its parent keeps it, and a candidate that does not
  // turn against the group is not taken. Pairs whose rotation cannot be measured (neither group
  // of three markers) count as turning. false: every residual counts (the seventh session's
  // rule). Experiment 04, 50 captures per condition, paired against false: dog gait edge F1
  // 0.933 -> 0.989 (rooted accuracy 0.934 -> 0.989), gait only ARI +0.019, every other
  // condition the same models.
  bool relink_turning_only = true;
  // Spatial tie-break of the parents (the votes and the nearest-mean tree; not kSpanningTree,
  // which keeps the smallest R^E): a candidate's R^E plus this many rigid thresholds (the R^E
  // of a rigid pair, step 2) per median inter-marker distance in the most static frame. Differences of R^E below the
  // noise edge carry no information (a gait moves the spine so little that the pelvis's
  // markers are as close in R^E to the neck as to the thorax); adjacent parts meet at a joint,
  // so among such candidates the one nearer in space wins. 0: R^E alone (the paper's votes).
  double vote_distance_weight = 1.0;
  // kBetter by default since the local scale (experiment 04, 50 captures per condition, paired
  // against kOff: ARI +0.004 to +0.016 on 9 of 11 conditions, level on the dense human, gait and
  // chain, edge F1 level everywhere, the real recordings unchanged); kBridge since issue 10's
  // sixth session (README, step 8: human ROM ARI +0.049 [+0.037, +0.062] paired against kBetter,
  // 50 captures, gait only -0.022).
  AxisMarkerRule axis_markers = AxisMarkerRule::kBridge;
  // A marker alone in its cluster and valid in fewer than this share of the frames is
  // unassigned; [0, 1]. 0.25: a ghost or an unlabelled fragment is seen for moments; a body part
  // is not claimed on a quarter of a capture by one marker.
  double min_valid_fraction = 0.25;
  // Computed points: two points whose distance stays within `computed_max_range_mm` over the
  // capture (R^E) are not both measured: a camera system's noise (0.02-0.5 mm sd) moves any
  // measured pair by more. Such pairs are model outputs written as points (Plug-in-Gait's segment
  // origins and axes HEDO, PELA, ..., joint centres at a fixed offset from a marker, kept to the
  // file's float precision). Of each set of points linked by such pairs, the first in file
  // order stays (acquisition software writes the measured markers before its model outputs);
  // the others are listed in the model's `computed`, left out of the thresholds, the clustering
  // and the parents, and then join the group of the point they follow. A capture in which
  // fewer than max(3, 10 %) of the points are outside such pairs is noise-free (synthetic):
  // nothing is computed. 0: off.
  double computed_max_range_mm = 0.01;  // mm

  bool IsValid(std::string* error) const;
  nlohmann::json ToJson() const;
};

// Per point of `RE`, the point a computed point follows (see AutoOptions::computed_max_range_mm),
// -1 for a point that is not computed.
std::vector<int> FindComputedPoints(const AutoOptions& options, const Eigen::MatrixXd& RE);

// Fills model->groups, root_group, distance_threshold, coherence_threshold, unassigned,
// marker_noise_mm and decisions from the ranges and the TDCB order of `trajectories`.
// `distance_mixture`: the mixture of R^E fitted with options.gmm (FitRangeMixture), to reuse one
// fit over many calls; nullptr fits it.
void InferAutoStructure(const AutoOptions& options, const PairwiseRangeOptions& range_options,
                        const Trajectories& trajectories, const PairwiseRanges& ranges, const TdcbResult& tdcb,
                        FbmModel* model, const RangeMixture* distance_mixture = nullptr);

}  // namespace fbm
