#include "fbm/gmm/em.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Core>
#include <numeric>
#include <random>

#include "fbm/core/error.h"
#include "fbm/gmm/equal_count_bins.h"

namespace fbm {
namespace {

struct Moments {
  double mean, sd;
};

Moments ComputeMoments(std::span<const double> x) {
  const double n = static_cast<double>(x.size());
  const double mean = std::accumulate(x.begin(), x.end(), 0.0) / n;
  double ss = 0;
  for (double v : x) ss += (v - mean) * (v - mean);
  return {mean, std::sqrt(ss / n)};
}

// One EM run from initial means on support points: values (count 1, within-bin variance 0) or
// equal-count bins (count c_b, mean m_b, within-bin variance v_b), whose values' expected
// log-density under N(m, s) is log N(m_b; m, s) - v_b / (2 s^2). Vectorised with Eigen arrays:
// responsibilities are a B x k column-major array. The log-likelihood it reports is of the
// support points (for bins, of the summary; the caller computes the raw one).
EmResult RunEm(const EmOptions& o, std::span<const double> points, std::span<const double> counts,
               std::span<const double> within, double n_values, std::vector<double> means, double data_sd,
               double sd_floor) {
  const int k = static_cast<int>(means.size());
  const auto B = static_cast<Eigen::Index>(points.size());
  const Eigen::Map<const Eigen::ArrayXd> x(points.data(), B), c(counts.data(), B), v(within.data(), B);
  Eigen::ArrayXd mean = Eigen::Map<const Eigen::ArrayXd>(means.data(), k);
  Eigen::ArrayXd sd = Eigen::ArrayXd::Constant(k, std::max(data_sd / k, sd_floor));
  Eigen::ArrayXd weight = Eigen::ArrayXd::Constant(k, 1.0 / k);
  Eigen::ArrayXXd resp(B, k);
  Eigen::ArrayXd top(B);
  double previous = -INFINITY;
  EmResult r;
  for (int it = 1; it <= o.max_iterations; ++it) {
    for (int j = 0; j < k; ++j) {
      const double offset = std::log(weight[j]) - std::log(sd[j]) - 0.5 * std::log(2.0 * std::numbers::pi);
      resp.col(j) = offset - ((x - mean[j]).square() + v) * (0.5 / (sd[j] * sd[j]));
    }
    top = resp.rowwise().maxCoeff();
    resp.colwise() -= top;
    resp = resp.exp();
    const Eigen::ArrayXd total = resp.rowwise().sum();
    const double ll = (c * (top + total.log())).sum();
    resp.colwise() /= total;
    resp.colwise() *= c;  // count-weighted responsibilities
    r.iterations = it;
    if (std::abs(ll - previous) <= o.tolerance * n_values) {
      r.converged = true;
      previous = ll;
      break;
    }
    previous = ll;
    // M step.
    for (int j = 0; j < k; ++j) {
      const double nk = resp.col(j).sum();
      if (nk < 1e-12) {  // an empty component keeps its place with a negligible weight
        weight[j] = 1e-300;
        continue;
      }
      mean[j] = (resp.col(j) * x).sum() / nk;
      sd[j] = std::max(std::sqrt((resp.col(j) * ((x - mean[j]).square() + v)).sum() / nk), sd_floor);
      weight[j] = nk / n_values;
    }
  }
  r.log_likelihood = previous;
  GaussianMixture g;
  for (int j = 0; j < k; ++j) {
    // A component that lost all support carries no information: drop it.
    if (weight[j] >= 1e-12) g.components.push_back({weight[j], mean[j], sd[j]});
  }
  double sum = 0;
  for (const auto& comp : g.components) sum += comp.weight;
  for (auto& comp : g.components) comp.weight /= sum;
  g.SortByMean();
  r.mixture = std::move(g);
  return r;
}

}  // namespace

bool EmOptions::IsValid(std::string* error) const {
  if (num_starts < 1 || max_iterations < 1) {
    *error = "EM needs num_starts >= 1 and max_iterations >= 1";
    return false;
  }
  if (max_support_points < 0 || (max_support_points > 0 && max_support_points < 100)) {
    *error = "EM needs max_support_points 0 (never bin) or at least 100";
    return false;
  }
  if (!(tolerance > 0) || !(min_sd_fraction >= 0) || !(min_sd_absolute > 0)) {
    *error = "EM needs tolerance > 0, min_sd_fraction >= 0 and min_sd_absolute > 0";
    return false;
  }
  return true;
}

double SdFloor(const EmOptions& o, std::span<const double> data) {
  return std::max(o.min_sd_absolute, o.min_sd_fraction * ComputeMoments(data).sd);
}

EmResult FitGaussianMixtureEm(const EmOptions& o, std::span<const double> x, int k) {
  std::string error;
  if (!o.IsValid(&error)) throw Error("gmm: " + error);
  FBM_CHECK(!x.empty());
  FBM_CHECK(k >= 1 && static_cast<std::size_t>(k) <= x.size());
  const Moments mom = ComputeMoments(x);
  const double floor = SdFloor(o, x);
  std::vector<double> sorted(x.begin(), x.end());
  std::sort(sorted.begin(), sorted.end());
  const bool binned = o.max_support_points > 0 && x.size() > static_cast<std::size_t>(o.max_support_points);
  ValueBins bins;
  if (binned) bins = EqualCountBins(sorted, o.max_support_points);
  // The points k-means++ draws from, with their counts.
  const std::span<const double> points = binned ? std::span<const double>(bins.mean) : x;
  const double n = static_cast<double>(x.size());
  std::vector<double> ones, zeros;
  if (!binned) ones.assign(x.size(), 1.0), zeros.assign(x.size(), 0.0);
  std::mt19937_64 rng(o.seed);
  EmResult best;
  best.log_likelihood = -INFINITY;
  for (int start = 0; start < o.num_starts; ++start) {
    std::vector<double> means;
    if (start == 0) {
      for (int j = 0; j < k; ++j) {
        means.push_back(sorted[static_cast<std::size_t>((j + 0.5) / k * static_cast<double>(sorted.size()))]);
      }
    } else {
      // k-means++ seeding: each next mean drawn with probability proportional to the squared
      // distance from the nearest chosen one (times the bin's count when binned).
      std::uniform_int_distribution<std::size_t> pick(0, points.size() - 1);
      means.push_back(points[pick(rng)]);
      std::vector<double> d2(points.size());
      while (static_cast<int>(means.size()) < k) {
        double total = 0;
        for (std::size_t i = 0; i < points.size(); ++i) {
          double d = INFINITY;
          for (double m : means) d = std::min(d, (points[i] - m) * (points[i] - m));
          if (binned) d *= bins.count[i];
          total += (d2[i] = d);
        }
        if (total <= 0) {
          means.push_back(points[pick(rng)]);
          continue;
        }
        std::uniform_real_distribution<double> u(0.0, total);
        double target = u(rng), acc = 0;
        std::size_t i = 0;
        for (; i + 1 < points.size(); ++i) {
          acc += d2[i];
          if (acc >= target) break;
        }
        means.push_back(points[i]);
      }
    }
    EmResult r = binned ? RunEm(o, bins.mean, bins.count, bins.within, n, std::move(means), mom.sd, floor)
                        : RunEm(o, x, ones, zeros, n, std::move(means), mom.sd, floor);
    if (r.log_likelihood > best.log_likelihood) best = std::move(r);
  }
  best.num_support_points = static_cast<int>(binned ? bins.mean.size() : x.size());
  if (binned) best.log_likelihood = best.mixture.LogLikelihood(x);
  return best;
}

}  // namespace fbm
