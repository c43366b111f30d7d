#pragma once
// The thresholds of eq. (5) of the seed paper, from a fitted mixture and the tuning parameter s:
//
//   T(s) = mu1 - |s| mu1            for s < 0,
//          mu1                      for s = 0,
//          mu1 + s (o(g1, g2) - mu1) for s > 0,
//
// where g1 is the component with the lowest mean mu1, g2 the next one, and o(g1, g2) the point
// between mu1 and mu2 where the weighted densities w1 N(x; mu1, sd1) and w2 N(x; mu2, sd2) cross,
// solved in closed form (a quadratic in x; linear when sd1 = sd2).
//
// Degenerate cases, each reported in ThresholdResult::note:
//  - no crossing between the means (one weighted density dominates the whole interval):
//    o = mu2 when g1 dominates, o = mu1 when g2 does;
//  - a single component (one population: all pairs alike, or all values equal): o = mu1 + 2 sd1,
//    so that s = 1 admits the population's bulk;
//  - an empty mixture (no known pairs): the threshold is NaN and nothing passes it.

#include <string>

#include "fbm/gmm/gaussian_mixture.h"

namespace fbm {

// The crossing of the weighted densities of a and b (a.mean <= b.mean) in [a.mean, b.mean];
// *found is false when there is none (then the rule above gives the value returned).
double WeightedDensityCrossing(const GaussianComponent& a, const GaussianComponent& b, bool* found);

struct ThresholdResult {
  double value = 0.0;  // T(s); NaN for an empty mixture
  double s = 1.0;
  double mu1 = 0.0;
  double crossing = 0.0;  // o(g1, g2)
  std::string note;       // "" in the regular case
};

ThresholdResult ComputeThreshold(const GaussianMixture& mixture, double s);

}  // namespace fbm
