#include "fbm/core/data_dir.h"

#include <cstdlib>

#ifndef FBM_DEFAULT_DATA_DIR
#define FBM_DEFAULT_DATA_DIR "../shared/data/real"
#endif

namespace fbm {

std::string DataDir() {
  if (const char* env = std::getenv("FBM_DATA_DIR"); env != nullptr && *env != '\0') return env;
  return FBM_DEFAULT_DATA_DIR;
}

}  // namespace fbm
