#include "fbm/gmm/internal/em_kernels.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "fbm/core/internal/exp_value.h"

namespace fbm::internal {
namespace {

// Points per block: the block's log-densities (k x kBlock) stay in L1 between the steps over
// it. A multiple of 4, so that every block but the last holds whole quads of FinishLaneSum.
constexpr std::size_t kBlock = 256;

// log(x) with the operations of Eigen 3.4's packet log for double without FMA
// (plog_impl_double: the cephes rational approximation of log(1 + f) on [sqrt(1/2), sqrt(2)),
// each multiply-add a product then a sum), so that it returns the same double as Eigen's
// .log() of a whole packet; special values as Eigen's (0 -> -inf, +inf -> +inf, negative or
// NaN -> a NaN, not Eigen's bits of it).
[[gnu::always_inline]] inline double EigenPacketLog(double input) {
  constexpr double kMinNormal = 2.2250738585072014e-308;
  double x = input < kMinNormal ? kMinNormal : input;
  // frexp: the mantissa in [0.5, 1) and the exponent, from the bits (x is normal here).
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(x);
  // The biased exponent (bits >> 52, at most 2047 here) as a double: put in the low bits of
  // 2^52's mantissa and take 2^52 away (exact; integer-to-double conversion would not vectorise).
  double e = std::bit_cast<double>((bits >> 52) | 0x4330000000000000ull) - 4503599627370496.0 - 1022.0;
  x = std::bit_cast<double>((bits & 0x800FFFFFFFFFFFFFull) | 0x3FE0000000000000ull);
  const bool below = x < 0.70710678118654752440E0;
  const double tmp = below ? x : 0.0;
  x = x - 1.0;
  e = e - (below ? 1.0 : 0.0);
  x = x + tmp;
  const double x2 = x * x, x3 = x2 * x;
  double y = 1.01875663804580931796E-4 * x + 4.97494994976747001425E-1;
  double y1 = 1.44989225341610930846E1 * x + 1.79368678507819816313E1;
  y = y * x + 4.70579119878881725854E0;
  y1 = y1 * x + 7.70838733755885391666E0;
  double num = y * x3 + y1;
  y = 1.0 * x + 1.12873587189167450590E1;
  y1 = 8.29875266912776603211E1 * x + 7.11544750618563894466E1;
  y = y * x + 4.52279145837532221105E1;
  y1 = y1 * x + 2.31251620126765340583E1;
  y = y * x3 + y1;
  num = num * x3;
  y = num / y;
  y = -0.5 * x2 + y;
  x = x + y;
  x = e * static_cast<double>(0.693147180559945309417232121458176568075500134360255254120680009493393621L) + x;  // EIGEN_LN2
  x = input == INFINITY ? INFINITY : x;
  x = !(input >= 0.0) ? std::numeric_limits<double>::quiet_NaN() : x;
  return input == 0.0 ? -INFINITY : x;
}

// Four lanes of FinishLaneSum's order as one vector (GCC vector extensions: lane q adds the
// terms 4 i + q in order, as the scalar definition does, so the same doubles in every clone);
// unaligned loads and stores through memcpy.
typedef double V4 __attribute__((vector_size(32)));

// lanes[0..4) += the quads of t[0, quads).
[[gnu::always_inline]] inline void AddQuads(double* lanes, const double* __restrict t, std::size_t quads) {
  V4 acc, term;
  std::memcpy(&acc, lanes, sizeof acc);
  for (std::size_t i = 0; i < quads; i += 4) {
    std::memcpy(&term, t + i, sizeof term);
    acc += term;
  }
  std::memcpy(lanes, &acc, sizeof acc);
}

}  // namespace

double FinishLaneSum(const double lanes[4], const double* rest, std::size_t num_rest) {
  double a0 = lanes[0] + lanes[2], a1 = lanes[1] + lanes[3];
  if (num_rest >= 2) a0 += rest[0], a1 += rest[1];
  double sum = a0 + a1;
  if (num_rest == 1) sum += rest[0];
  if (num_rest == 3) sum += rest[2];
  return sum;
}

void EigenPacketLogArray(const double* in, double* out, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out[i] = EigenPacketLog(in[i]);
}

std::size_t EmPassScratchSize(int k) { return (static_cast<std::size_t>(k) + 1) * kBlock + 8 * static_cast<std::size_t>(k); }

// Lanes start at -0.0, the identity of addition for every double (+0.0 + -0.0 is +0.0), so the
// first quad's terms enter as themselves, as Eigen's first packets do.
[[gnu::target_clones("avx512f", "avx2", "default")]] void EmResponsibilityPass(const EmPassInput& in,
                                                                                const EmPassOutput& out,
                                                                                double* scratch) {
  const std::size_t n = in.n, k = static_cast<std::size_t>(in.k);
  double* const terms = scratch + k * kBlock;  // kBlock: one block's log-likelihood terms
  double* const lanes = terms + kBlock;        // k x (4 weight lanes, 4 moment lanes)
  std::fill(lanes, lanes + 8 * k, -0.0);
  double ll_lanes[4] = {-0.0, -0.0, -0.0, -0.0};
  double ll_rest[3];
  for (std::size_t b = 0; b < n; b += kBlock) {
    const std::size_t m = std::min(kBlock, n - b), quads = m & ~std::size_t{3};
    const double* __restrict x = in.x + b;
    const double* __restrict v = in.within + b;
    const double* __restrict c = in.count + b;
    double* __restrict top = out.top + b;
    double* __restrict total = out.total + b;
    double* __restrict term = terms;
    for (std::size_t j = 0; j < k; ++j) {
      double* __restrict r = scratch + j * kBlock;
      const double mean = in.mean[j], offset = in.offset[j], scale = in.scale[j];
      for (std::size_t i = 0; i < m; ++i) {
        const double d = x[i] - mean;
        r[i] = offset - (d * d + v[i]) * scale;
      }
    }
    for (std::size_t i = 0; i < m; ++i) top[i] = scratch[i];
    for (std::size_t j = 1; j < k; ++j) {
      const double* __restrict r = scratch + j * kBlock;
      for (std::size_t i = 0; i < m; ++i) top[i] = r[i] > top[i] ? r[i] : top[i];
    }
    for (std::size_t i = 0; i < m; ++i) total[i] = 0.0;
    for (std::size_t j = 0; j < k; ++j) {
      double* __restrict r = scratch + j * kBlock;
      for (std::size_t i = 0; i < m; ++i) {
        r[i] = ExpNonPositiveValue(r[i] - top[i]);
        total[i] += r[i];
      }
    }
    // The log-likelihood's terms c (top + log total); Eigen takes an odd last value's log with
    // std::log (its scalar tail).
    for (std::size_t i = 0; i < m; ++i) term[i] = c[i] * (top[i] + EigenPacketLog(total[i]));
    if (b + m == n && n % 2 == 1) term[m - 1] = c[m - 1] * (top[m - 1] + std::log(total[m - 1]));
    AddQuads(ll_lanes, term, quads);
    for (std::size_t i = quads; i < m; ++i) ll_rest[i - quads] = term[i];
    for (std::size_t j = 0; j < k; ++j) {
      const double* __restrict e = scratch + j * kBlock;
      double* __restrict w = out.resp + j * n + b;
      for (std::size_t i = 0; i < m; ++i) w[i] = e[i] / total[i] * c[i];
    }
    // Each component's weight and moment lanes, as two vectors of four.
    for (std::size_t j = 0; j < k; ++j) {
      const double* __restrict w = out.resp + j * n + b;
      V4 lw, lx, wi, xi;
      std::memcpy(&lw, lanes + 8 * j, sizeof lw);
      std::memcpy(&lx, lanes + 8 * j + 4, sizeof lx);
      for (std::size_t i = 0; i < quads; i += 4) {
        std::memcpy(&wi, w + i, sizeof wi);
        std::memcpy(&xi, x + i, sizeof xi);
        lw += wi;
        lx += wi * xi;
      }
      std::memcpy(lanes + 8 * j, &lw, sizeof lw);
      std::memcpy(lanes + 8 * j + 4, &lx, sizeof lx);
    }
  }
  const std::size_t quads = n & ~std::size_t{3}, rest = n - quads;
  *out.log_likelihood = FinishLaneSum(ll_lanes, ll_rest, rest);
  for (std::size_t j = 0; j < k; ++j) {
    const double* w = out.resp + j * n + quads;
    double moments[3];
    for (std::size_t t = 0; t < rest; ++t) moments[t] = w[t] * in.x[quads + t];
    out.weight_sum[j] = FinishLaneSum(lanes + 8 * j, w, rest);
    out.moment_sum[j] = FinishLaneSum(lanes + 8 * j + 4, moments, rest);
  }
}

[[gnu::target_clones("avx512f", "avx2", "default")]] void WeightedSquareSums(std::size_t n, int num_components,
                                                                                const double* resp, const double* x,
                                                                                const double* within,
                                                                                const double* mean, double* sums) {
  const std::size_t quads = n & ~std::size_t{3}, rest = n - quads;
  for (std::size_t j = 0; j < static_cast<std::size_t>(num_components); ++j) {
    const double* __restrict w = resp + j * n;
    const double mj = mean[j];
    const V4 mean4 = {mj, mj, mj, mj};
    V4 lanes = {-0.0, -0.0, -0.0, -0.0};
    for (std::size_t i = 0; i < quads; i += 4) {
      V4 xi, wi, vi;
      std::memcpy(&xi, x + i, sizeof xi);
      std::memcpy(&wi, w + i, sizeof wi);
      std::memcpy(&vi, within + i, sizeof vi);
      const V4 d = xi - mean4;
      lanes += wi * (d * d + vi);
    }
    double terms[3], l[4];
    for (std::size_t t = 0; t < rest; ++t) {
      const double d = x[quads + t] - mj;
      terms[t] = w[quads + t] * (d * d + within[quads + t]);
    }
    std::memcpy(l, &lanes, sizeof l);
    sums[j] = FinishLaneSum(l, terms, rest);
  }
}

}  // namespace fbm::internal
