#include "fbm/core/gaps.h"

#include <algorithm>

namespace fbm {

GapStatistics ComputeGapStatistics(const Trajectories& t, int marker) {
  GapStatistics s;
  const std::uint8_t* v = t.MarkerValidity(marker);
  long total_gap = 0;
  int run = 0;
  for (int f = 0; f <= t.NumFrames(); ++f) {
    if (f < t.NumFrames() && !v[f]) {
      ++run;
      continue;
    }
    if (run > 0) {
      ++s.num_gaps;
      total_gap += run;
      s.longest_gap = std::max(s.longest_gap, run);
      run = 0;
    }
    if (f < t.NumFrames()) ++s.num_valid;
  }
  s.mean_gap = s.num_gaps > 0 ? static_cast<double>(total_gap) / s.num_gaps : 0.0;
  return s;
}

}  // namespace fbm
