#pragma once
// The pairwise statistics of the seed paper, for every pair of markers A, B.
//
//  Eq. (1)  D^E_AB(n) = |P_A(n) - P_B(n)|, over frames where both markers are valid;
//           R^E_AB = P_99.5(D^E_AB) - P_0.5(D^E_AB)                      (DistanceRange).
//  Eq. (2)  Delta_k(n) = P_k(n) - P_k(n-1), defined only when frames n-1 and n are both valid;
//           cos_AB(n) = Delta_A . Delta_B / (|Delta_A| |Delta_B|).
//           The seed prints |Delta_A| + |Delta_B| as the denominator, which is not a cosine
//           (it has units of length and is unbounded); fbm uses the product by default and keeps
//           the literal sum as CosineDenominator::kSumOfNorms.
//  Eq. (3)  D^c_AB(n) = w (1 - cos_AB(n)), w = 0.5 (|Delta_A| + |Delta_B|);
//           R^c_AB = P_99(D^c_AB) - P_1(D^c_AB)                           (CoherenceRange).
//           Frames where either gradient has zero length are excluded: the cosine is undefined
//           there (a marker at rest, or a repeated sample).
//
// A pair whose number of usable frames is below `min_common_frames` (for either statistic) is
// unknown: NaN in both matrices, false in `known`, and listed in `unknown_pairs`. Downstream code
// treats unknown as "no evidence", never as zero.
//
// Cost: M(M-1)/2 pairs x N frames. The pairs are shared out over `num_threads` threads; each
// thread owns its scratch buffers (no allocation per pair) and percentiles use linear-time
// selection.

#include <cmath>
#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "fbm/core/trajectories.h"
#include "fbm/stats/quantile.h"

namespace fbm {

enum class CosineDenominator {
  kProductOfNorms,  // the true cosine (default)
  kSumOfNorms,      // eq. (2) as printed in the seed paper
};

struct PairwiseRangeOptions {
  // Percentile levels of R^E (eq. 1): the paper's 0.5 and 99.5. Range 0 <= low < high <= 100.
  double distance_low_percent = 0.5;
  double distance_high_percent = 99.5;
  // Percentile levels of R^c (eq. 3): the paper's 1 and 99.
  double coherence_low_percent = 1.0;
  double coherence_high_percent = 99.0;
  CosineDenominator cosine = CosineDenominator::kProductOfNorms;
  // The gradient of eq. (2) over this many frames, Delta_k(n) = P_k(n) - P_k(n - lag); the
  // paper's 1. At 100-200 Hz the one-frame gradient of a slow segment is mostly noise; a lag
  // of L frames raises the motion L times against the same noise. >= 1.
  int gradient_lag_frames = 1;
  QuantileMethod quantile = QuantileMethod::kLinear;  // numpy's default
  // Fewer usable frames than this make a pair unknown. 20 frames keep the outer percentiles of a
  // short trial from resting on one or two samples; >= 1.
  int min_common_frames = 20;
  // 0: all hardware threads.
  int num_threads = 0;
  // R^c as well as R^E. False computes R^E only (about half the work; callers that use R^E
  // alone, such as `--method auto` without `--auto-coherence`): coherence_range is then NaN off
  // the diagonal; R^E, the frame counts and which pairs are known are the same to the bit (a
  // pair still needs min_common_frames frames with both gradients defined, so a marker that
  // never moves stays without known pairs).
  bool coherence = true;
  // Called after each block of pairs with the number of pairs it finished (M (M - 1) / 2 in
  // all), from the worker threads, so it must be thread-safe; for progress bars. Null: none.
  std::function<void(std::size_t pairs_done)> on_pairs_done;

  bool IsValid(std::string* error) const;
};

struct PairwiseRanges {
  Eigen::MatrixXd distance_range;   // R^E, M x M, symmetric, 0 on the diagonal, NaN if unknown
  Eigen::MatrixXd coherence_range;  // R^c, likewise
  Eigen::MatrixXi common_frames;    // frames with both markers valid
  Eigen::MatrixXi gradient_frames;  // frames with both gradients defined and non-zero
  std::vector<std::pair<int, int>> unknown_pairs;  // (a, b), a < b

  bool Known(int a, int b) const { return !std::isnan(distance_range(a, b)); }
};

PairwiseRanges ComputePairwiseRanges(const PairwiseRangeOptions& options, const Trajectories& trajectories);

}  // namespace fbm
