#include "fbm/gmm/equal_count_bins.h"

#include "fbm/core/error.h"

namespace fbm {

ValueBins EqualCountBins(std::span<const double> v, int bins) {
  FBM_CHECK(bins >= 1);
  ValueBins out;
  const std::size_t n = v.size();
  for (int b = 0; b < bins; ++b) {
    const auto lo = static_cast<std::size_t>(static_cast<double>(n) * b / bins);
    const auto hi = static_cast<std::size_t>(static_cast<double>(n) * (b + 1) / bins);
    if (hi <= lo) continue;
    double sum = 0;
    for (std::size_t i = lo; i < hi; ++i) sum += v[i];
    const double mean = sum / static_cast<double>(hi - lo);
    double ss = 0;
    for (std::size_t i = lo; i < hi; ++i) ss += (v[i] - mean) * (v[i] - mean);
    out.mean.push_back(mean);
    out.count.push_back(static_cast<double>(hi - lo));
    out.within.push_back(ss / static_cast<double>(hi - lo));
  }
  return out;
}

}  // namespace fbm
