#include "fbm/gmm/threshold.h"

#include <cmath>
#include <limits>
#include <vector>

#include "fbm/core/error.h"

namespace fbm {

double WeightedDensityCrossing(const GaussianComponent& g1, const GaussianComponent& g2, bool* found) {
  FBM_CHECK(g1.mean <= g2.mean);
  // log w1 N(x; m1, s1) = log w2 N(x; m2, s2)  <=>  a x^2 + b x + c = 0 with
  const double v1 = g1.sd * g1.sd, v2 = g2.sd * g2.sd;
  const double a = 0.5 / v2 - 0.5 / v1;
  const double b = g1.mean / v1 - g2.mean / v2;
  const double c = 0.5 * g2.mean * g2.mean / v2 - 0.5 * g1.mean * g1.mean / v1 +
                   std::log(g1.weight / g1.sd) - std::log(g2.weight / g2.sd);
  // f(x) = log(w1 N1(x)) - log(w2 N2(x)): positive where g1's weighted density is the larger.
  auto f = [&](double x) { return a * x * x + b * x + c; };
  std::vector<double> roots;
  const double scale = std::abs(b) + std::abs(a) * (std::abs(g1.mean) + std::abs(g2.mean));
  if (std::abs(a) <= 1e-12 * scale) {
    if (b != 0) roots.push_back(-c / b);
  } else {
    const double disc = b * b - 4 * a * c;
    if (disc >= 0) {
      // Numerically stable pair of roots.
      const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
      roots.push_back(q / a);
      if (q != 0) roots.push_back(c / q);
    }
  }
  double best = std::numeric_limits<double>::infinity();
  for (double r : roots) {
    if (r >= g1.mean && r <= g2.mean && r < best) best = r;
  }
  *found = std::isfinite(best);
  if (*found) return best;
  return f(g2.mean) > 0 ? g2.mean : g1.mean;
}

ThresholdResult ComputeThreshold(const GaussianMixture& mixture, double s) {
  ThresholdResult r;
  r.s = s;
  if (mixture.components.empty()) {
    r.value = r.mu1 = r.crossing = std::numeric_limits<double>::quiet_NaN();
    r.note = "no values: nothing passes the threshold";
    return r;
  }
  const GaussianComponent& g1 = mixture.components[0];
  r.mu1 = g1.mean;
  if (mixture.NumComponents() == 1) {
    r.crossing = g1.mean + 2.0 * g1.sd;
    r.note = "a single component: o = mu1 + 2 sd1";
  } else {
    bool found = false;
    r.crossing = WeightedDensityCrossing(g1, mixture.components[1], &found);
    if (!found) {
      r.note = r.crossing == mixture.components[1].mean
                   ? "no crossing between mu1 and mu2 (g1 dominates): o = mu2"
                   : "no crossing between mu1 and mu2 (g2 dominates): o = mu1";
    }
  }
  if (s < 0) {
    r.value = r.mu1 - std::abs(s) * r.mu1;
  } else if (s == 0) {
    r.value = r.mu1;
  } else {
    r.value = r.mu1 + s * (r.crossing - r.mu1);
  }
  return r;
}

}  // namespace fbm
