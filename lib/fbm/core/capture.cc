#include "fbm/core/capture.h"

namespace fbm {

int Capture::FindMarker(const std::string& label) const {
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] == label) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace fbm
