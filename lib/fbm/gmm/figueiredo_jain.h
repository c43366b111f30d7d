#pragma once
// Unsupervised learning of a finite Gaussian mixture: Figueiredo & Jain, "Unsupervised learning
// of finite mixture models", IEEE TPAMI 24(3), 2002.
//
// Start from kmax components (means at distinct data points drawn with the seed, equal
// weights, covariances sigma^2 I with sigma^2 a tenth of the data's mean variance per
// dimension). Component-wise EM (CEM^2): for each component in turn, its responsibilities
// from the current mixture, then the minimum-message-length weight update
//   alpha_m = max(0, sum_i w_m(i) - N/2) / sum_j max(0, sum_i w_j(i) - N/2),
// which annihilates a component supported by fewer than N/2 points (N: free parameters of one
// component), then its mean and covariance. Iterate until the message length
//   L = N/2 sum_{alpha_m > 0} log(n alpha_m / 12) + k/2 log(n / 12) + k (N + 1) / 2 - log p(Y)
// changes by less than `tolerance` relatively; keep a deep copy of the best solution so far;
// then remove the weakest component and iterate again, down to kmin. The solution with the
// smallest message length is returned.
//
// Departures, each an option: a covariance floor (a component never gets a variance below
// floor^2 per dimension, floor = max(min_sd_absolute, min_sd_fraction x the data's sd in that
// dimension); without it a component collapses onto duplicated or quantised values), and, for
// data larger than `max_support_points`, equal-count bins instead of the raw points (1-D: of the
// sorted values; d-D: the leaves of a k-d tree cut at medians along the widest dimension), each
// with its count, mean and within-bin covariance, which the E step (tr(cov^-1 W) / 2) and the M
// step add back; each level's message length is then re-evaluated on the raw values. 0 keeps
// every point.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fbm/gmm/gaussian_mixture.h"

namespace fbm {

enum class CovarianceType { kFull, kDiagonal };

// Which message length the outer loop minimises.
//  kPaper: eq. (17) of the paper, N/2 sum log(n alpha_m / 12) + k/2 log(n / 12) + k (N + 1)/2 - log p.
//  kReferenceCode: the authors' MATLAB mixtures4.m, N/2 sum log alpha_m + (N + 1)/2 k log n - log p,
//    which charges each component about (N + 1)/2 x 1.5 nats more.
enum class FigueiredoJainCriterion { kPaper, kReferenceCode };

struct FigueiredoJainOptions {
  int kmax = 10;  // >= kmin
  int kmin = 1;   // >= 1
  // Relative change of the message length that ends the inner loop. The authors' demos use
  // 1e-4. Until issue 11 1e-7, where a level crawls while a component drains away (1 225 values:
  // 848 sweeps at 6 components, 33 at 1e-5); 1e-5 is 40x faster and selected better in
  // experiment 01 (1 000 values: recovery of the true K 0.665 -> 0.960 separated) and on the
  // 24-marker chain of experiment 03 (ARI 0.946 -> 0.972; the other bodies within 0.007).
  double tolerance = 1e-5;
  int max_sweeps_per_level = 2000;  // CEM^2 sweeps over all components per number of components
  CovarianceType covariance = CovarianceType::kFull;
  FigueiredoJainCriterion message_length = FigueiredoJainCriterion::kPaper;
  // Optional departure: a component supported by fewer than this many values is annihilated
  // too (the paper: only below N/2). Below 12 values the MML term N/2 log(n alpha / 12) turns
  // from a cost into a reward, and 1-D fits of about 1 000 values keep tiny components hugging
  // a handful of close values; 12 curbs that, but also dissolves genuinely small clusters (the
  // rigid pairs of a small body). 0 (default) is the paper's rule. Capped at the number of
  // values.
  double min_support = 0.0;
  double min_sd_fraction = 1e-3;
  double min_sd_absolute = 1e-9;
  // Bin larger inputs into this many equal-count bins (any dimension); 0: never bin.
  int max_support_points = 8000;
  std::uint64_t seed = 1;

  bool IsValid(std::string* error) const;
};

// A d-dimensional mixture (means d x 1, covariances d x d).
struct MultivariateMixture {
  std::vector<double> weights;
  std::vector<Eigen::VectorXd> means;
  std::vector<Eigen::MatrixXd> covariances;
  int NumComponents() const { return static_cast<int>(weights.size()); }
};

struct MessageLengthStep {
  int num_components = 0;  // k_nz at convergence of this level
  double message_length = 0.0;
  int sweeps = 0;
};

struct FigueiredoJainResult {
  MultivariateMixture mixture;  // the best (smallest message length); deep copy
  double message_length = 0.0;
  double log_likelihood = 0.0;
  std::vector<MessageLengthStep> path;  // the outer loop, one entry per level
  int num_points = 0;                   // n (after binning: still the number of values)
  int num_support_points = 0;           // points or bins the EM ran on
  std::string message;                  // why kmax was reduced, ...
};

// `data` is d x n, one column per point; n >= 1 and finite (FBM_CHECK).
FigueiredoJainResult FitFigueiredoJain(const FigueiredoJainOptions& options, const Eigen::MatrixXd& data);

// 1-D convenience: the best mixture as a GaussianMixture sorted by mean.
GaussianMixture ToGaussianMixture(const MultivariateMixture& mixture);

}  // namespace fbm
