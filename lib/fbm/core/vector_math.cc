#include "fbm/core/internal/vector_math.h"

#include "fbm/core/internal/exp_value.h"

namespace fbm::internal {

[[gnu::target_clones("avx512f", "avx2", "default")]] void ExpArray(const double* in, double* out, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out[i] = ExpValue(in[i]);
}

[[gnu::target_clones("avx512f", "avx2", "default")]] void ExpDifferenceArray(const double* in, const double* shift, double* out,
                                                                              std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out[i] = ExpValue(in[i] - shift[i]);
}

}  // namespace fbm::internal
