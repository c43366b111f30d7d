#pragma once
// The one place where real recordings are found: the environment variable FBM_DATA_DIR, or else
// the checkout's ../shared/data/real (fixed at configure time, CMake cache FBM_DEFAULT_DATA_DIR).

#include <string>

namespace fbm {

std::string DataDir();

}  // namespace fbm
