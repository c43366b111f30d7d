#pragma once
// Choosing and fitting the mixture behind a threshold: the one interface the thresholds of
// eq. (5) consume. Selectors: BIC over 1..kmax components of EM (the default), AIC, the
// Figueiredo-Jain minimum message length (eq. 17 of their paper, "fj", or their code's, "fj-code"),
// or a fixed number of components. BIC is the default on the evidence of experiment 03 (the
// whole inference, paired over 50 captures per condition): on rigid chains of 12 and 24 markers
// it gives better structures than FJ (mean ARI 0.987 vs 0.916 on 12 markers), on full bodies
// the selectors do not differ. Values may be fitted raw (the paper) or as log(value + 1e-6).

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "fbm/gmm/em.h"
#include "fbm/gmm/figueiredo_jain.h"
#include "fbm/gmm/gaussian_mixture.h"

namespace fbm {

enum class MixtureSelector { kFigueiredoJain, kBic, kAic, kFixed };
enum class MixtureTransform { kIdentity, kLog };

struct MixtureFitOptions {
  MixtureSelector selector = MixtureSelector::kBic;
  // Largest number of components (BIC's and AIC's last, FJ's start); 1..20. Pairwise ranges of
  // a body have a few modes (same part, adjacent parts, distant parts); 6 leaves room.
  int kmax = 6;
  // The paper fits the raw values; kLog fits log(value + 1e-6) and maps the threshold back.
  MixtureTransform transform = MixtureTransform::kIdentity;
  // Components for MixtureSelector::kFixed; >= 1.
  int fixed_k = 2;
  // FJ starts from, and BIC and AIC try, at most n / min_values_per_component components: with few values, components
  // that hug one or two values win on likelihood faster than BIC's penalty grows (36 pairs of
  // 9 markers otherwise select 6 components). 10 values per component; >= 1.
  int min_values_per_component = 10;
  // FJ's message length: eq. (17) of the paper ("fj"), or that of the authors' MATLAB code
  // mixtures4.m ("fj-code"), which charges each component about 1.5 (N + 1) / 2 nats more.
  FigueiredoJainCriterion fj_criterion = FigueiredoJainCriterion::kPaper;
  // FJ's relative change of the message length that ends a level (figueiredo_jain.h).
  double fj_tolerance = FigueiredoJainOptions{}.tolerance;
  EmOptions em;
  // Threads for the BIC/AIC fits of k = 1..kmax, which are independent (0: all hardware
  // threads). The result does not depend on it.
  int num_threads = 0;

  bool IsValid(std::string* error) const;
  // "fj", "fj-code", "bic", "aic" or "fixed:K".
  std::string SelectorName() const;
  std::string TransformName() const { return transform == MixtureTransform::kLog ? "log" : "identity"; }
};

// Parses "fj", "fj-code", "bic", "aic" or "fixed:K" into options->selector / fj_criterion /
// fixed_k; false otherwise.
bool ParseMixtureSelector(std::string_view text, MixtureFitOptions* options);

struct MixtureFit {
  GaussianMixture mixture;  // sorted by mean, in the transformed domain; empty without values
  int num_values = 0;
  int num_distinct = 0;
  // The selection criterion as tried: BIC or AIC for k = 1, 2, ...; FJ's message length along
  // its outer loop (k = criterion_k); empty for a fixed k.
  std::vector<double> criterion;
  std::vector<int> criterion_k;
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
