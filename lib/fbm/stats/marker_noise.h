#pragma once
// Measurement noise of each marker, estimated from its own trajectory.
//
// A trajectory is smooth motion plus noise. The k-th order finite difference
//   Delta^k x(n) = sum_{j=0..k} (-1)^j C(k, j) x(n + j)
// of white noise of standard deviation sigma has variance C(2k, k) sigma^2 (20 sigma^2 for k = 3),
// while a smooth motion of frequency f and amplitude A contributes about A (2 pi f / rate)^k,
// which shrinks fast with k: at 100 Hz a 100 mm, 2 Hz motion leaves 0.2 mm in the third
// difference. The estimate is robust (1.4826 x median absolute deviation of the differences of
// all three coordinates), so fast bursts of motion and label swaps, which touch few frames, do
// not inflate it. Only runs of k + 1 consecutive valid frames contribute.
//
// Caveat: noise correlated in time (AR(1), filtered data) has less high-frequency power than
// white noise of the same variance, so the estimate is then a lower bound: what the noise adds
// from frame to frame, not its full variance.

#include <string>
#include <vector>

#include "fbm/core/trajectories.h"

namespace fbm {

struct MarkerNoiseOptions {
  // Order k of the finite difference; 1..6. 3 keeps smooth motion out at 50-200 Hz while the
  // variance factor C(2k, k) stays moderate.
  int difference_order = 3;
  // Fewer usable differences than this give NaN for the marker; >= 1.
  int min_differences = 20;
  // Threads over the markers (0: all hardware threads); the result does not depend on it.
  int num_threads = 0;

  bool IsValid(std::string* error) const;
};

struct MarkerNoise {
  std::vector<double> sigma_mm;  // per marker, per coordinate; NaN when too few differences
  std::vector<int> differences;  // per marker, frames that contributed
  // The median of the finite sigma_mm, NaN if none: the capture's typical noise.
  double median_sigma_mm = 0.0;
};

MarkerNoise EstimateMarkerNoise(const MarkerNoiseOptions& options, const Trajectories& trajectories);

}  // namespace fbm
