#include "fbm/core/fbm_model.h"

#include <algorithm>

namespace fbm {

int FbmModel::GroupOf(int marker) const {
  for (const auto& g : groups) {
    if (std::find(g.markers.begin(), g.markers.end(), marker) != g.markers.end()) return g.id;
  }
  return -1;
}

}  // namespace fbm
