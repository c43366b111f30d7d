#pragma once
// A one-dimensional Gaussian mixture: the type every fitter (EM with BIC, a fixed K, and later
// Figueiredo-Jain) returns and the thresholds of eq. (5) consume.

#include <span>
#include <vector>

#include "fbm/core/gaussian_component.h"

namespace fbm {


struct GaussianMixture {
  std::vector<GaussianComponent> components;  // sorted by increasing mean

  int NumComponents() const { return static_cast<int>(components.size()); }
  // Weighted density of component k at x: w_k N(x; mu_k, sd_k^2).
  double WeightedDensity(int k, double x) const;
  double Density(double x) const;
  double LogLikelihood(std::span<const double> data) const;  // MixtureLogLikelihood1d
  // Sorts the components by mean (ties by weight, descending).
  void SortByMean();
};

// log N(x; mean, sd^2).
double LogNormalDensity(double x, double mean, double sd);

// sum_i log sum_j w_j N(x_i; mean_j, var_j) in blocks of values on the stack (log-sum-exp per
// value); at most 128 components.
double MixtureLogLikelihood1d(std::span<const double> weights, std::span<const double> means,
                              std::span<const double> variances, std::span<const double> x);

}  // namespace fbm
