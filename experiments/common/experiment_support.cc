#include "experiments/common/experiment_support.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

namespace fbm::experiments {
namespace {

std::vector<double> SortedFinite(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  std::sort(v.begin(), v.end());
  return v;
}

constexpr double kZ95 = 1.959963984540054;

}  // namespace

double Quantile(std::vector<double> v, double p) {
  v = SortedFinite(std::move(v));
  if (v.empty()) return NAN;
  const double h = static_cast<double>(v.size() - 1) * p;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  return v[lo] + (h - static_cast<double>(lo)) * (v[std::min(lo + 1, v.size() - 1)] - v[lo]);
}

std::pair<double, double> Wilson(int k, int n) {
  if (n <= 0) return {NAN, NAN};
  const double z = kZ95, p = static_cast<double>(k) / n;
  const double centre = (p + z * z / (2 * n)) / (1 + z * z / n);
  const double half = z * std::sqrt(p * (1 - p) / n + z * z / (4.0 * n * n)) / (1 + z * z / n);
  return {centre - half, centre + half};
}

std::pair<double, double> QuantileInterval(std::vector<double> v, double p) {
  v = SortedFinite(std::move(v));
  if (v.empty()) return {NAN, NAN};
  const double n = static_cast<double>(v.size());
  const double half = kZ95 * std::sqrt(n * p * (1.0 - p));
  const auto rank = [&](double r) {
    return v[static_cast<std::size_t>(std::clamp(std::round(r) - 1.0, 0.0, n - 1.0))];
  };
  return {rank(n * p - half), rank(n * p + half + 1.0)};
}

double Mean(const std::vector<double>& v) {
  double sum = 0.0;
  int n = 0;
  for (double x : v) {
    if (!std::isfinite(x)) continue;
    sum += x;
    ++n;
  }
  return n > 0 ? sum / n : NAN;
}

std::pair<double, double> BootstrapMeanInterval(const std::vector<double>& v, std::uint64_t seed, int resamples) {
  const std::vector<double> x = SortedFinite(v);
  if (x.empty()) return {NAN, NAN};
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, x.size() - 1);
  std::vector<double> means(static_cast<std::size_t>(resamples));
  for (double& m : means) {
    double sum = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) sum += x[pick(rng)];
    m = sum / static_cast<double>(x.size());
  }
  return {Quantile(means, 0.025), Quantile(means, 0.975)};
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
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ULL + condition * 0xBF58476D1CE4E5B9ULL + trial * 0x94D049BB133111EBULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace fbm::experiments
