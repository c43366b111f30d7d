#include "fbm/gmm/gaussian_mixture.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "fbm/core/error.h"

namespace fbm {

double LogNormalDensity(double x, double mean, double sd) {
  const double z = (x - mean) / sd;
  return -0.5 * z * z - std::log(sd) - 0.5 * std::log(2.0 * std::numbers::pi);
}

double GaussianMixture::WeightedDensity(int k, double x) const {
  const GaussianComponent& c = components[static_cast<std::size_t>(k)];
  return c.weight * std::exp(LogNormalDensity(x, c.mean, c.sd));
}

double GaussianMixture::Density(double x) const {
  double s = 0;
  for (int k = 0; k < NumComponents(); ++k) s += WeightedDensity(k, x);
  return s;
}

double GaussianMixture::LogLikelihood(std::span<const double> data) const {
  std::vector<double> w, m, v;
  for (const auto& c : components) w.push_back(c.weight), m.push_back(c.mean), v.push_back(c.sd * c.sd);
  return MixtureLogLikelihood1d(w, m, v, data);
}

double MixtureLogLikelihood1d(std::span<const double> weights, std::span<const double> means,
                              std::span<const double> variances, std::span<const double> x) {
  constexpr std::size_t kMax = 128;
  const std::size_t k = weights.size();
  FBM_CHECK(k <= kMax && means.size() == k && variances.size() == k);
  double offset[kMax], inv2v[kMax], terms[kMax];
  for (std::size_t j = 0; j < k; ++j) {
    inv2v[j] = 0.5 / variances[j];
    offset[j] = std::log(weights[j]) - 0.5 * std::log(2 * std::numbers::pi * variances[j]);
  }
  double total_ll = 0;
  for (double xi : x) {
    double top = -INFINITY;
    for (std::size_t j = 0; j < k; ++j) {
      const double dx = xi - means[j];
      terms[j] = offset[j] - dx * dx * inv2v[j];
      top = std::max(top, terms[j]);
    }
    double sum = 0;
    for (std::size_t j = 0; j < k; ++j) sum += std::exp(terms[j] - top);
    total_ll += top + std::log(sum);
  }
  return total_ll;
}

void GaussianMixture::SortByMean() {
  std::sort(components.begin(), components.end(), [](const GaussianComponent& a, const GaussianComponent& b) {
    return a.mean != b.mean ? a.mean < b.mean : a.weight > b.weight;
  });
}

}  // namespace fbm
