// libFuzzer target: the numbers `fbm gmm` reads from a CSV column, and the mixture fitted to them.
#include "fbm/gmm/mixture_fit.h"
#include "fbm/gmm/threshold.h"
#include "fbm/io/values_csv.h"
#include "tests/fuzz/fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  return fbm::fuzz::Run([&] {
    const int column = 1 + data[0] % 3;  // the first byte picks the column
    const fbm::ValuesColumn v = fbm::ParseValuesColumn(fbm::fuzz::Text(data + 1, size - 1), "fuzz.csv", column);
    if (v.values.size() > 4000) return;  // the fit's cost, not its robustness, grows from here
    fbm::MixtureFitOptions o;
    o.num_threads = 1;
    o.kmax = 4;
    const fbm::MixtureFit fit = fbm::FitMixture(o, v.values);
    (void)fbm::ComputeThreshold(fit.mixture, 1.0);
  });
}
