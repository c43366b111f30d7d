#pragma once
// One component of a 1-D Gaussian mixture. It lives in core because models (core/fbm_model.h)
// record the fitted components; the fitting is in gmm/.

namespace fbm {

struct GaussianComponent {
  double weight = 1.0;  // mixing proportion, the weights of a mixture sum to 1
  double mean = 0.0;
  double sd = 1.0;  // standard deviation, > 0
};

}  // namespace fbm
