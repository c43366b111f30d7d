#include "fbm/gmm/mixture_fit.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "fbm/core/error.h"

namespace fbm {

bool MixtureFitOptions::IsValid(std::string* error) const {
  if (kmax < 1 || kmax > 20) {
    *error = "gmm kmax must be between 1 and 20";
    return false;
  }
  if (min_values_per_component < 1) {
    *error = "gmm min_values_per_component must be at least 1";
    return false;
  }
  if (fixed_k < 1 || fixed_k > 20) {
    *error = "a fixed number of gmm components must be between 1 and 20";
    return false;
  }
  return em.IsValid(error);
}

std::string MixtureFitOptions::SelectorName() const {
  return selector == MixtureSelector::kBic ? "bic" : "fixed:" + std::to_string(fixed_k);
}

bool ParseMixtureSelector(std::string_view text, MixtureFitOptions* options) {
  if (text == "bic") {
    options->selector = MixtureSelector::kBic;
    return true;
  }
  if (text.rfind("fixed:", 0) == 0) {
    const std::string_view n = text.substr(6);
    int k = 0;
    const auto [p, ec] = std::from_chars(n.data(), n.data() + n.size(), k);
    if (ec != std::errc() || p != n.data() + n.size() || k < 1) return false;
    options->selector = MixtureSelector::kFixed;
    options->fixed_k = k;
    return true;
  }
  return false;
}

MixtureFit FitMixture(const MixtureFitOptions& options, std::span<const double> values) {
  std::string error;
  if (!options.IsValid(&error)) throw Error(error);
  MixtureFit fit;
  fit.num_values = static_cast<int>(values.size());
  for (double v : values) FBM_CHECK(std::isfinite(v));
  if (values.empty()) {
    fit.message = "no values to fit";
    return fit;
  }
  std::vector<double> sorted(values.begin(), values.end());
  std::sort(sorted.begin(), sorted.end());
  fit.num_distinct = static_cast<int>(std::unique(sorted.begin(), sorted.end()) - sorted.begin());
  const int wanted = options.selector == MixtureSelector::kBic ? options.kmax : options.fixed_k;
  int kmax = std::min(wanted, fit.num_distinct);
  if (kmax < wanted) {
    fit.message = "only " + std::to_string(fit.num_distinct) + " distinct values: at most " + std::to_string(kmax) +
                  " components";
  }
  if (options.selector == MixtureSelector::kBic) {
    const int by_size = std::max(1, fit.num_values / options.min_values_per_component);
    if (by_size < kmax) {
      kmax = by_size;
      fit.message = std::to_string(fit.num_values) + " values: BIC tries at most " + std::to_string(kmax) +
                    " components (" + std::to_string(options.min_values_per_component) + " values each)";
    }
  }
  const double n = static_cast<double>(values.size());
  if (options.selector == MixtureSelector::kFixed) {
    EmResult r = FitGaussianMixtureEm(options.em, values, kmax);
    fit.mixture = std::move(r.mixture);
    fit.log_likelihood = r.log_likelihood;
    return fit;
  }
  double best = INFINITY;
  for (int k = 1; k <= kmax; ++k) {
    EmResult r = FitGaussianMixtureEm(options.em, values, k);
    const double bic = -2.0 * r.log_likelihood + (3.0 * k - 1.0) * std::log(n);  // 3k - 1 free parameters
    fit.criterion.push_back(bic);
    if (bic < best) {
      best = bic;
      fit.mixture = std::move(r.mixture);
      fit.log_likelihood = r.log_likelihood;
    }
  }
  return fit;
}

}  // namespace fbm
