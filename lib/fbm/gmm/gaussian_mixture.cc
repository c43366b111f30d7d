#include "fbm/gmm/gaussian_mixture.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "fbm/core/error.h"
#include "fbm/core/internal/vector_math.h"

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
  constexpr std::size_t kMax = 128, kBlock = 256;
  const std::size_t k = weights.size();
  FBM_CHECK(k <= kMax && means.size() == k && variances.size() == k);
  double offset[kMax], inv2v[kMax];
  for (std::size_t j = 0; j < k; ++j) {
    inv2v[j] = 0.5 / variances[j];
    offset[j] = std::log(weights[j]) - 0.5 * std::log(2 * std::numbers::pi * variances[j]);
  }
  // Blocks of values: each component's log-density for the block, their maximum, then the
  // exps of the differences by the vectorised kernel (within 2 ulp of std::exp) and one log per
  // value; the blocks' buffers live on the stack.
  double terms[kBlock], top[kBlock], sum[kBlock];
  double total_ll = 0;
  for (std::size_t begin = 0; begin < x.size(); begin += kBlock) {
    const std::size_t n = std::min(kBlock, x.size() - begin);
    const double* xb = x.data() + begin;
    std::fill(top, top + n, -INFINITY);
    std::fill(sum, sum + n, 0.0);
    for (std::size_t j = 0; j < k; ++j) {
      for (std::size_t i = 0; i < n; ++i) {
        const double dx = xb[i] - means[j];
        top[i] = std::max(top[i], offset[j] - dx * dx * inv2v[j]);
      }
    }
    for (std::size_t j = 0; j < k; ++j) {
      for (std::size_t i = 0; i < n; ++i) {
        const double dx = xb[i] - means[j];
        terms[i] = offset[j] - dx * dx * inv2v[j];
      }
      internal::ExpDifferenceArray(terms, top, terms, n);
      for (std::size_t i = 0; i < n; ++i) sum[i] += terms[i];
    }
    for (std::size_t i = 0; i < n; ++i) total_ll += top[i] + std::log(sum[i]);
  }
  return total_ll;
}

void GaussianMixture::SortByMean() {
  std::sort(components.begin(), components.end(), [](const GaussianComponent& a, const GaussianComponent& b) {
    return a.mean != b.mean ? a.mean < b.mean : a.weight > b.weight;
  });
}

}  // namespace fbm
