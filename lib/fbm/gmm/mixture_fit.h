#pragma once
// Choosing and fitting the mixture behind a threshold: the one interface the thresholds of
// eq. (5) consume. Selectors: BIC over 1..kmax components (the default until the
// Figueiredo-Jain selector lands), or a fixed number of components.

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "fbm/gmm/em.h"
#include "fbm/gmm/gaussian_mixture.h"

namespace fbm {

enum class MixtureSelector { kBic, kFixed };

struct MixtureFitOptions {
  MixtureSelector selector = MixtureSelector::kBic;
  // Largest number of components BIC tries; 1..20. Pairwise ranges of a body have a few modes
  // (same part, adjacent parts, distant parts); 6 leaves room for more.
  int kmax = 6;
  // Components for MixtureSelector::kFixed; >= 1.
  int fixed_k = 2;
  // BIC tries at most n / min_values_per_component components: with few values, components
  // that hug one or two values win on likelihood faster than BIC's penalty grows (36 pairs of
  // 9 markers otherwise select 6 components). 10 values per component; >= 1.
  int min_values_per_component = 10;
  EmOptions em;

  bool IsValid(std::string* error) const;
  // "bic" or "fixed:K".
  std::string SelectorName() const;
};

// Parses "bic" or "fixed:K" into options->selector / fixed_k; false when the text is neither.
bool ParseMixtureSelector(std::string_view text, MixtureFitOptions* options);

struct MixtureFit {
  GaussianMixture mixture;  // sorted by mean; empty when there were no values
  int num_values = 0;
  int num_distinct = 0;
  // The selection criterion (BIC) for k = 1, 2, ... as tried; empty for a fixed k.
  std::vector<double> criterion;
  double log_likelihood = 0.0;
  // Why fewer components than asked were possible (too few distinct values), or why the fit is
  // empty; "" otherwise.
  std::string message;
};

// Fits the values (non-finite values are FBM_CHECK failures: callers drop unknown pairs).
// The number of components never exceeds the number of distinct values, nor (for BIC)
// n / min_values_per_component. No values give an
// empty mixture with a message.
MixtureFit FitMixture(const MixtureFitOptions& options, std::span<const double> values);

}  // namespace fbm
