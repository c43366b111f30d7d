#include "fbm/gmm/mixture_fit.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numeric>

#include "fbm/core/error.h"
#include "fbm/core/internal/sort_doubles.h"
#include "fbm/gmm/figueiredo_jain.h"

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
  if (!(fj_tolerance > 0)) {
    *error = "gmm fj tolerance must be > 0";
    return false;
  }
  if (num_threads < 0) {
    *error = "gmm num_threads must be >= 0";
    return false;
  }
  if (fixed_k < 1 || fixed_k > 20) {
    *error = "a fixed number of gmm components must be between 1 and 20";
    return false;
  }
  return em.IsValid(error);
}

std::string MixtureFitOptions::SelectorName() const {
  switch (selector) {
    case MixtureSelector::kFigueiredoJain: return fj_criterion == FigueiredoJainCriterion::kPaper ? "fj" : "fj-code";
    case MixtureSelector::kBic: return "bic";
    case MixtureSelector::kAic: return "aic";
    case MixtureSelector::kFixed: return "fixed:" + std::to_string(fixed_k);
  }
  return "?";
}

bool ParseMixtureSelector(std::string_view text, MixtureFitOptions* options) {
  if (text == "fj-code") {
    options->selector = MixtureSelector::kFigueiredoJain;
    options->fj_criterion = FigueiredoJainCriterion::kReferenceCode;
    return true;
  }
  for (auto s : {MixtureSelector::kFigueiredoJain, MixtureSelector::kBic, MixtureSelector::kAic}) {
    MixtureFitOptions probe;
    probe.selector = s;
    if (text == probe.SelectorName()) {
      options->selector = s;
      options->fj_criterion = FigueiredoJainCriterion::kPaper;
      return true;
    }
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
  internal::SortDoubles(sorted);
  fit.num_distinct = 1;
  for (std::size_t i = 1; i < sorted.size(); ++i) fit.num_distinct += sorted[i] != sorted[i - 1];
  if (options.selector == MixtureSelector::kFigueiredoJain) {
    FigueiredoJainOptions fj;
    // FJ's message length favours components of fewer than 12 values (log(n alpha / 12) < 0):
    // like BIC, start from at most n / min_values_per_component components.
    fj.kmax = std::max(1, std::min(options.kmax, fit.num_values / options.min_values_per_component));
    fj.seed = options.em.seed;
    fj.message_length = options.fj_criterion;
    fj.tolerance = options.fj_tolerance;
    fj.min_sd_fraction = options.em.min_sd_fraction;
    fj.min_sd_absolute = options.em.min_sd_absolute;
    const Eigen::MatrixXd x = Eigen::Map<const Eigen::MatrixXd>(values.data(), 1, static_cast<Eigen::Index>(values.size()));
    const FigueiredoJainResult r = FitFigueiredoJain(fj, x);
    fit.mixture = ToGaussianMixture(r.mixture);
    fit.log_likelihood = r.log_likelihood;
    for (const auto& step : r.path) {
      fit.criterion.push_back(step.message_length);
      fit.criterion_k.push_back(step.num_components);
    }
    fit.message = r.message;
    if (fj.kmax < options.kmax && fit.message.empty()) {
      fit.message = std::to_string(fit.num_values) + " values: fj starts from " + std::to_string(fj.kmax) + " components (" +
                    std::to_string(options.min_values_per_component) + " values each)";
    }
    return fit;
  }
  const bool by_criterion = options.selector == MixtureSelector::kBic || options.selector == MixtureSelector::kAic;
  const int wanted = by_criterion ? options.kmax : options.fixed_k;
  int kmax = std::min(wanted, fit.num_distinct);
  if (kmax < wanted) {
    fit.message = "only " + std::to_string(fit.num_distinct) + " distinct values: at most " + std::to_string(kmax) +
                  " components";
  }
  if (by_criterion) {
    const int by_size = std::max(1, fit.num_values / options.min_values_per_component);
    if (by_size < kmax) {
      kmax = by_size;
      fit.message = std::to_string(fit.num_values) + " values: " + options.SelectorName() + " tries at most " + std::to_string(kmax) +
                    " components (" + std::to_string(options.min_values_per_component) + " values each)";
    }
  }
  const double n = static_cast<double>(values.size());
  if (options.selector == MixtureSelector::kFixed) {
    const int ks[] = {kmax};
    EmResult r = std::move(FitGaussianMixturesEm(options.em, values, sorted, ks, options.num_threads).front());
    fit.mixture = std::move(r.mixture);
    fit.log_likelihood = r.log_likelihood;
    return fit;
  }
  // The fits of k = 1..kmax are independent: their starts run side by side.
  std::vector<int> ks(static_cast<std::size_t>(kmax));
  std::iota(ks.begin(), ks.end(), 1);
  std::vector<EmResult> fits = FitGaussianMixturesEm(options.em, values, sorted, ks, options.num_threads);
  double best = INFINITY;
  for (int k = 1; k <= kmax; ++k) {
    EmResult& r = fits[static_cast<std::size_t>(k - 1)];
    // 3k - 1 free parameters.
    const double penalty = options.selector == MixtureSelector::kBic ? std::log(n) : 2.0;
    const double bic = -2.0 * r.log_likelihood + (3.0 * k - 1.0) * penalty;
    fit.criterion.push_back(bic);
    fit.criterion_k.push_back(k);
    if (bic < best) {
      best = bic;
      fit.mixture = std::move(r.mixture);
      fit.log_likelihood = r.log_likelihood;
    }
  }
  return fit;
}

}  // namespace fbm
