#include "fbm/gmm/gaussian_mixture.h"

#include <algorithm>
#include <cmath>
#include <numbers>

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
  double ll = 0;
  std::vector<double> logs(components.size());
  for (double x : data) {
    double top = -INFINITY;
    for (std::size_t k = 0; k < components.size(); ++k) {
      logs[k] = std::log(components[k].weight) + LogNormalDensity(x, components[k].mean, components[k].sd);
      top = std::max(top, logs[k]);
    }
    double s = 0;
    for (double l : logs) s += std::exp(l - top);
    ll += top + std::log(s);
  }
  return ll;
}

void GaussianMixture::SortByMean() {
  std::sort(components.begin(), components.end(), [](const GaussianComponent& a, const GaussianComponent& b) {
    return a.mean != b.mean ? a.mean < b.mean : a.weight > b.weight;
  });
}

}  // namespace fbm
