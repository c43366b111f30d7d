#include "fbm/structure/range_threshold.h"

#include <cmath>
#include <vector>

#include "fbm/gmm/threshold.h"

namespace fbm {
namespace {
// The log transform's offset keeps exact zeros (noise-free rigid pairs) finite.
constexpr double kLogOffset = 1e-6;
}  // namespace

RangeMixture FitRangeMixture(const char* criterion, const MixtureFitOptions& gmm, const Eigen::MatrixXd& range) {
  const bool log = gmm.transform == MixtureTransform::kLog;
  std::vector<double> values;
  for (int a = 0; a < range.rows(); ++a) {
    for (int b = a + 1; b < range.cols(); ++b) {
      if (!std::isnan(range(a, b))) values.push_back(log ? std::log(range(a, b) + kLogOffset) : range(a, b));
    }
  }
  return {criterion, gmm, FitMixture(gmm, values)};
}

FbmThreshold RangeThreshold(const RangeMixture& m, double s) {
  const bool log = m.options.transform == MixtureTransform::kLog;
  const ThresholdResult t = ComputeThreshold(m.fit.mixture, s);
  FbmThreshold out;
  out.criterion = m.criterion;
  out.transform = m.options.TransformName();
  out.value = log ? std::exp(t.value) - kLogOffset : t.value;
  out.s = s;
  out.mu1 = t.mu1;
  out.crossing = t.crossing;
  out.components = m.fit.mixture.components;
  out.selector = m.options.SelectorName();
  out.criterion_path = m.fit.criterion;
  out.num_values = m.fit.num_values;
  out.note = t.note;
  if (!m.fit.message.empty()) out.note += (out.note.empty() ? "" : "; ") + m.fit.message;
  return out;
}

FbmThreshold ComputeRangeThreshold(const char* criterion, const MixtureFitOptions& gmm, const Eigen::MatrixXd& range,
                                   double s) {
  return RangeThreshold(FitRangeMixture(criterion, gmm, range), s);
}

}  // namespace fbm
