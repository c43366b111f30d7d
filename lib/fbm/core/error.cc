#include "fbm/core/error.h"

#include <cstdio>
#include <cstdlib>

namespace fbm::internal {

void CheckFailed(const char* file, int line, const char* condition) {
  std::fprintf(stderr, "fbm: internal check failed at %s:%d: %s\n", file, line, condition);
  std::abort();
}

}  // namespace fbm::internal
