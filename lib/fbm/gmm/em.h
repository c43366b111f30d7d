#pragma once
// Expectation-maximisation for a 1-D Gaussian mixture with a fixed number of components, from
// several seeded starts (the first at evenly spaced quantiles, the others k-means++-style at
// data points drawn with the seed); the start with the highest log-likelihood wins.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "fbm/gmm/gaussian_mixture.h"

namespace fbm {

// kNone: plain EM (the default). kSquarem: SQUAREM extrapolation (Varadhan & Roland 2008)
// between plain EM steps: the same fixed points and stopping rule in a third to a sixth of the
// steps, but plain EM stops on a crawl short of the fixed point, and the better-converged
// mixtures SQUAREM finds select differently enough to change the paper's structures: in
// experiment 03 (50 captures each, BIC) mean ARI 0.801 -> 0.777 on the dense human and 0.791 ->
// 0.779 on the human ROM, more groups. Kept as an option, not the default.
enum class EmAcceleration { kNone, kSquarem };

struct EmOptions {
  // Independent starts; >= 1. The deterministic quantile start plus two k-means++ starts; more
  // cost time linearly and changed no selected mixture in the tests.
  int num_starts = 3;
  // EM steps per start (plain and SQUAREM steps alike).
  int max_iterations = 500;
  EmAcceleration acceleration = EmAcceleration::kNone;
  // Stop when the mean log-likelihood per value changes by less than this (nats); scikit-learn
  // uses 1e-3 on the same scale. Plain EM on pairwise ranges stops on a crawl, and where it
  // stops changes the selections. 1e-5 selected better in both experiments that judge them
  // (issue 11: experiment 01, BIC/AIC recovery of the true K equal or higher in every cell;
  // experiment 03, BIC, mean ARI 0.801 -> 0.813 dense human, 0.791 -> 0.794 human ROM, level
  // elsewhere; results/*/em_tolerance_1e-5) and is 2-8x faster, but the default stays 1e-6:
  // `--method paper` keeps the outputs of the build before `--method auto` (tested), and
  // --method auto was measured with 1e-6. `fbm infer --gmm-tolerance 1e-5` chooses it.
  double tolerance = 1e-6;
  // Variance floor: a component's sd never drops below
  // max(min_sd_absolute, min_sd_fraction x sd of the data). Without it a component collapses
  // onto one repeated value and the likelihood diverges (duplicated or quantised data).
  double min_sd_fraction = 1e-3;
  double min_sd_absolute = 1e-9;
  // Above this many values, EM runs on this many equal-count bins of the sorted values
  // (equal_count_bins.h: each bin's count, mean and within-bin variance enter the E and M steps
  // exactly for one Gaussian), as Figueiredo-Jain does; the log-likelihood returned, on which
  // BIC and AIC select, is always that of the raw values. 0: never bin.
  int max_support_points = 8000;
  std::uint64_t seed = 1;

  bool IsValid(std::string* error) const;
};

struct EmResult {
  // Sorted by mean. A component that lost all support (weight < 1e-12) is dropped, so the
  // mixture may have fewer than k components.
  GaussianMixture mixture;
  double log_likelihood = 0.0;
  int iterations = 0;  // of the winning start
  bool converged = false;
  int num_support_points = 0;  // values, or bins the EM ran on
};

// Fits `k` components (1 <= k <= data.size(), data non-empty and finite: FBM_CHECK).
EmResult FitGaussianMixtureEm(const EmOptions& options, std::span<const double> data, int k);
// The same, with `sorted` the values of `data` in ascending order (for callers that fit several
// k to one data set and sort it once; the result is the same to the bit).
EmResult FitGaussianMixtureEm(const EmOptions& options, std::span<const double> data, std::span<const double> sorted, int k);

// The fits of several numbers of components to one data set (each k in `ks` as above), the same
// to the bit as FitGaussianMixtureEm of each: the values' moments and bins are computed once,
// and the starts of all k run as separate jobs, the largest k first, on up to `num_threads`
// threads (0: all hardware threads); the result does not depend on it.
std::vector<EmResult> FitGaussianMixturesEm(const EmOptions& options, std::span<const double> data, std::span<const double> sorted,
                                            std::span<const int> ks, int num_threads = 1);

// The sd floor that EmOptions implies for `data`.
double SdFloor(const EmOptions& options, std::span<const double> data);

}  // namespace fbm
