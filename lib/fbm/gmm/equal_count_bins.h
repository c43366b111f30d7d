#pragma once
// Equal-count bins of sorted 1-D values: the summary the mixture fits run on above a size (the
// EM of em.h and Figueiredo-Jain). Bin b holds the values of ranks [n b / B, n (b + 1) / B), and
// keeps their count, mean and variance about that mean, so that a Gaussian's expected log-density
// over the bin's values is exact: log N(mean) - within / (2 sd^2).

#include <span>
#include <vector>

namespace fbm {

struct ValueBins {
  std::vector<double> mean, count, within;  // per bin; within: the variance of its values
};

// `sorted` ascending, 1 <= bins; empty bins (more bins than values) are left out.
ValueBins EqualCountBins(std::span<const double> sorted, int bins);

}  // namespace fbm
