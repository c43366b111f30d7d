#pragma once
// The threshold of one criterion (R^E or R^c) from a Gaussian mixture fitted to its known pair
// values, eq. (5) of the seed paper: both inference methods use it (the paper's on raw values by
// default, `--method auto` on log values). The fit and the threshold are two steps so that a
// sweep over s fits each mixture once.

#include <string>

#include <Eigen/Core>

#include "fbm/core/fbm_model.h"
#include "fbm/gmm/mixture_fit.h"

namespace fbm {

struct RangeMixture {
  std::string criterion;  // "distance" or "coherence"
  MixtureFitOptions options;
  MixtureFit fit;
};

// `range` is M x M with NaN for unknown pairs; the values above the diagonal are fitted. With
// `gmm.transform` log, the mixture is of log(R + 1e-6).
RangeMixture FitRangeMixture(const char* criterion, const MixtureFitOptions& gmm, const Eigen::MatrixXd& range);

// T(s) of eq. (5) in the criterion's units (mu1, o and the components stay in the fitted domain,
// as recorded).
FbmThreshold RangeThreshold(const RangeMixture& mixture, double s);

// Both steps.
FbmThreshold ComputeRangeThreshold(const char* criterion, const MixtureFitOptions& gmm, const Eigen::MatrixXd& range,
                                   double s);

}  // namespace fbm
