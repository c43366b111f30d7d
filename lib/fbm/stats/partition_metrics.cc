#include "fbm/stats/partition_metrics.h"

#include <cmath>
#include <map>

#include "fbm/core/error.h"

namespace fbm {

PartitionAgreement ComparePartitions(const std::vector<int>& a, const std::vector<int>& b) {
  FBM_CHECK(a.size() == b.size());
  PartitionAgreement r;
  const double n = static_cast<double>(a.size());
  if (a.empty()) {
    r.adjusted_rand_index = r.normalized_mutual_information = 1.0;
    return r;
  }
  std::map<std::pair<int, int>, double> joint;
  std::map<int, double> ca, cb;
  for (std::size_t i = 0; i < a.size(); ++i) {
    joint[{a[i], b[i]}] += 1;
    ca[a[i]] += 1;
    cb[b[i]] += 1;
  }
  auto pairs = [](double x) { return x * (x - 1) / 2; };
  double index = 0, sum_a = 0, sum_b = 0;
  for (const auto& [k, v] : joint) index += pairs(v);
  for (const auto& [k, v] : ca) sum_a += pairs(v);
  for (const auto& [k, v] : cb) sum_b += pairs(v);
  const double expected = sum_a * sum_b / pairs(n);
  const double max_index = 0.5 * (sum_a + sum_b);
  r.adjusted_rand_index = max_index == expected ? 1.0 : (index - expected) / (max_index - expected);
  double ha = 0, hb = 0, mi = 0;
  for (const auto& [k, v] : ca) ha -= v / n * std::log(v / n);
  for (const auto& [k, v] : cb) hb -= v / n * std::log(v / n);
  for (const auto& [k, v] : joint) mi += v / n * std::log(v * n / (ca[k.first] * cb[k.second]));
  r.normalized_mutual_information = (ha + hb) == 0 ? 1.0 : mi / (0.5 * (ha + hb));
  r.variation_of_information = std::max(0.0, ha + hb - 2 * mi);
  return r;
}

}  // namespace fbm
