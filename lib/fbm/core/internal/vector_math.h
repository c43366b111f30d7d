#pragma once
// exp over arrays, vectorised: the mixture fits spend most of their time in exp of their
// log-densities, and Eigen's packet exp for double on the baseline x86-64 (SSE2) costs about
// 5 ns per value here. These loops are compiled for AVX-512 and AVX2 as well as the baseline and
// the best the CPU supports is chosen at run time (GCC target_clones; AVX-512 took BIC over
// k = 1..6 on 8 256 values from 64 to 51 ms with the paper's EM, from 8.1 to 6.1 ms with
// auto's); plain loops only, so no inline template is shared between the builds. Each value
// goes through the same operations in every clone (no FMA: -ffp-contract=off), so the values
// are the same on every CPU. The EM step's fused pass (gmm/internal/em_kernels.h) inlines the
// same exp (exp_value.h).
//
// Accuracy: within 2 ulp of std::exp for inputs in [-708, 709.7] (tested), 0 below -708.39
// (where std::exp is subnormal or 0; a responsibility that small counts for nothing), +inf above
// 709.78, NaN for NaN.

#include <cstddef>

namespace fbm::internal {

// out[i] = exp(in[i]); in and out may be the same array.
void ExpArray(const double* in, double* out, std::size_t n);

// out[i] = exp(in[i] - shift[i]).
void ExpDifferenceArray(const double* in, const double* shift, double* out, std::size_t n);

}  // namespace fbm::internal
