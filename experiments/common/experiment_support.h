#pragma once
// Bookkeeping shared by the experiment drivers: the source revision recorded in every run.json,
// trial seeds, and the statistics of lib/fbm/stats/confidence_intervals.h in the shape the
// drivers print (pairs, finite values only).

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

// The source tree, for GitRevision(FBM_SOURCE_DIR); the build sets it per experiment target.
#ifndef FBM_SOURCE_DIR
#define FBM_SOURCE_DIR "."
#endif

namespace fbm::experiments {

// The p-quantile (numpy's linear definition) of the finite values of v; NaN if none.
double Quantile(std::vector<double> v, double p);

// Wilson score interval (95 %) for a proportion k / n.
std::pair<double, double> Wilson(int k, int n);

// Distribution-free 95 % confidence interval for the p-quantile of the finite values of v: the
// order statistics of equal binomial tails (fbm::QuantileConfidenceInterval; until issue 12 the
// ranks n p -+ 1.96 sqrt(n p (1 - p)) of the normal approximation).
std::pair<double, double> QuantileInterval(std::vector<double> v, double p);

// Percentile bootstrap 95 % confidence interval for the mean of the finite values of v, sorted
// (`resamples` resamples drawn with `seed`; fbm::BootstrapReplicates and PercentileInterval).
std::pair<double, double> BootstrapMeanInterval(const std::vector<double>& v, std::uint64_t seed, int resamples = 2000);

// Mean of the finite values of v; NaN if none.
double Mean(const std::vector<double>& v);

// `git describe --always --dirty` of the source tree when the experiment runs, or "unknown".
std::string GitRevision(const std::string& source_dir);

// A seed for (base seed, condition, trial): SplitMix64 of their combination, so that trials are
// independent of each other and of the order they run in.
std::uint64_t TrialSeed(std::uint64_t seed, std::uint64_t condition, std::uint64_t trial);

}  // namespace fbm::experiments
