#include "experiments/common/experiment_support.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "fbm/core/internal/seed_mix.h"
#include "fbm/stats/confidence_intervals.h"
#include "fbm/stats/quantile.h"

namespace fbm::experiments {

double Quantile(std::vector<double> v, double p) {
  v = SortedFinite(v);
  if (v.empty()) return NAN;
  return Percentile(v, 100.0 * p, QuantileMethod::kLinear);
}

std::pair<double, double> Wilson(int k, int n) {
  const Interval i = WilsonInterval(k, n);
  return {i.low, i.high};
}

std::pair<double, double> QuantileInterval(std::vector<double> v, double p) {
  const Interval i = QuantileConfidenceInterval(v, p).interval;
  return {i.low, i.high};
}

double Mean(const std::vector<double>& v) { return FiniteMean(v); }

std::pair<double, double> BootstrapMeanInterval(const std::vector<double>& v, std::uint64_t seed, int resamples) {
  const std::vector<double> x = SortedFinite(v);
  if (x.empty()) return {NAN, NAN};
  const Interval i = PercentileInterval(BootstrapReplicates(x, resamples, seed));
  return {i.low, i.high};
}

std::string GitRevision(const std::string& source_dir) {
  std::string out;
  const std::string cmd = "git -C '" + source_dir + "' describe --always --dirty 2>/dev/null";
  if (FILE* p = popen(cmd.c_str(), "r")) {
    char buf[128];
    while (std::fgets(buf, sizeof buf, p) != nullptr) out += buf;
    pclose(p);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out.empty() ? "unknown" : out;
}

std::uint64_t TrialSeed(std::uint64_t seed, std::uint64_t condition, std::uint64_t trial) {
  return internal::MixSeed(seed * 0x9E3779B97F4A7C15ULL + condition * 0xBF58476D1CE4E5B9ULL + trial * 0x94D049BB133111EBULL);
}

}  // namespace fbm::experiments
