#pragma once
// exp of one double, branch-free so that loops over it vectorise: the kernel of ExpArray
// (vector_math.h) and of the EM step's fused pass (gmm/internal/em_kernels.cc). Always inlined,
// so each caller's target_clones build compiles it for its own instruction set; the operations
// are the same in every build (compile callers with -ffp-contract=off), so are the values.

#include <bit>
#include <cmath>
#include <cstdint>

namespace fbm::internal {

// exp(x) = 2^n exp(r), n = round(x / ln 2), r = x - n ln 2 in [-ln2/2, ln2/2] (ln 2 split in a
// high part exact in n ln2_hi and a low part), exp(r) by its Taylor series to r^13 (remainder
// below 5e-18 relative), 2^n built in the exponent bits. Branch-free, so it vectorises.
struct ExpParts {
  double p;        // exp(r)
  std::int64_t n;  // the power of two
};

// The part both forms share, for a clamped argument xc in [-708.39, 709.78].
[[gnu::always_inline]] inline ExpParts ExpReduced(double xc) {
  constexpr double kLog2e = 1.4426950408889634074;
  constexpr double kLn2Hi = 6.93147180369123816490e-01, kLn2Lo = 1.90821492927058770002e-10;
  constexpr double kRound = 6755399441055744.0;  // 1.5 * 2^52: adding it rounds to an integer
  const double shifted = xc * kLog2e + kRound;
  const double n = shifted - kRound;
  const double r = (xc - n * kLn2Hi) - n * kLn2Lo;
  double p = 1.0 / 6227020800.0;  // 1 / 13!
  p = p * r + 1.0 / 479001600.0;
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  // The low bits of `shifted` hold n (two's complement).
  return {p, std::bit_cast<std::int64_t>(shifted) - std::bit_cast<std::int64_t>(kRound)};
}

[[gnu::always_inline]] inline double ExpValue(double x) {
  double xc = x < -708.39 ? -708.39 : x;
  xc = xc > 709.78 ? 709.78 : xc;
  xc = x != x ? 0.0 : xc;
  const ExpParts e = ExpReduced(xc);
  // 2^n: n + 1023 into the exponent. n is at most 1024 after the clamp, so 2^n is split in two
  // factors to stay finite up to 709.78.
  const std::int64_t half = e.n >> 1;
  const double a = std::bit_cast<double>((half + 1023) << 52);
  const double b = std::bit_cast<double>((e.n - half + 1023) << 52);
  double y = e.p * a * b;
  y = x < -708.39 ? 0.0 : y;
  y = x > 709.78 ? INFINITY : y;
  return x != x ? x : y;
}

// ExpValue(x) for x <= 0 (not NaN), with fewer operations: no upper clamp and no NaN handling
// (NaN gives a NaN), and 2^n in one factor (n >= -1022 after the clamp, so it is a normal
// double; multiplying by it and by its two halves rounds the same exact product once). The same
// doubles as ExpValue on that domain (tested); the EM step's exp, whose arguments are
// log-densities minus their maximum.
[[gnu::always_inline]] inline double ExpNonPositiveValue(double x) {
  const ExpParts e = ExpReduced(x < -708.39 ? -708.39 : x);
  const double y = e.p * std::bit_cast<double>((e.n + 1023) << 52);
  return x < -708.39 ? 0.0 : y;
}

}  // namespace fbm::internal
