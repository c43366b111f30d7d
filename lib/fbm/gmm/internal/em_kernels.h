#pragma once
// The fused pass of one EM step of a 1-D Gaussian mixture (em.cc): log-densities,
// responsibilities and the M step's first sums in one sweep over cache-sized blocks of the
// support points, instead of a pass over all of them per operation and component. Compiled for
// AVX-512 and AVX2 as well as the baseline (GCC target_clones, chosen at run time), without
// contraction into FMA. Each value goes through the operations of the Eigen expressions this
// replaced, and each sum adds its terms in the order Eigen 3.4's vectorised sum of a double
// array does on the baseline x86-64 (FinishLaneSum), so the step gives the same doubles as before
// on every CPU (tested against those expressions).

#include <cstddef>

namespace fbm::internal {

// One E step and the M step's first sums, for n support points (x, count, within: value or bin
// mean, count, within-bin variance) and k components (offset = log w - log sd - log(2 pi) / 2,
// mean, scale = 0.5 / sd^2):
//   r_j     = offset_j - ((x - mean_j)^2 + within) scale_j
//   top     = max_j r_j
//   e_j     = exp(r_j - top),  total = sum_j e_j (j in order)
//   resp_j  = e_j / total * count            (resp: n x k, column-major)
//   weight_sum_j = sum resp_j,  moment_sum_j = sum resp_j x  (in FinishLaneSum's order)
//   log_likelihood = sum count (top + log total)               (in FinishLaneSum's order)
// `scratch` holds EmPassScratchSize(k) doubles.
struct EmPassInput {
  std::size_t n = 0;
  const double *x = nullptr, *count = nullptr, *within = nullptr;
  int k = 0;
  const double *offset = nullptr, *mean = nullptr, *scale = nullptr;
};
struct EmPassOutput {
  double *top = nullptr, *total = nullptr, *resp = nullptr;
  double *weight_sum = nullptr, *moment_sum = nullptr;
  double* log_likelihood = nullptr;  // sum c (top + log total), log as Eigen's .log() gives it
};
std::size_t EmPassScratchSize(int k);
void EmResponsibilityPass(const EmPassInput& in, const EmPassOutput& out, double* scratch);

// sums[j] = sum_i resp_j[i] ((x[i] - mean[j])^2 + within[i]) over n points for the k
// components (resp: n x k, column-major, as the pass writes it), each in FinishLaneSum's order.
void WeightedSquareSums(std::size_t n, int k, const double* resp, const double* x, const double* within,
                        const double* mean, double* sums);

// out[i] = log(in[i]) by the operations of Eigen 3.4's packet log for double (without FMA), the
// pass's log: the same double as Eigen's .log() of a whole SSE2 packet (tested).
void EigenPacketLogArray(const double* in, double* out, std::size_t n);

// The sum of n terms t[0..n) in the order of Eigen 3.4's vectorised .sum() with two SSE2 packet
// accumulators: four interleaved lanes over the whole quads, lanes 0 + 2 and 1 + 3, the pair
// left after the quads added to those, the two added, then the last odd term. `lanes` holds
// the quads' lane sums, `rest` the n mod 4 terms after them.
double FinishLaneSum(const double lanes[4], const double* rest, std::size_t num_rest);

}  // namespace fbm::internal
