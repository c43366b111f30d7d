#include "fbm/gmm/em.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "fbm/core/error.h"
#include "fbm/core/internal/parallel.h"
#include "fbm/core/internal/sort_doubles.h"
#include "fbm/gmm/equal_count_bins.h"
#include "fbm/gmm/internal/em_kernels.h"

namespace fbm {
namespace {

struct Moments {
  double mean, sd;
};

Eigen::Map<const Eigen::ArrayXd> Map(std::span<const double> x) {
  return {x.data(), static_cast<Eigen::Index>(x.size())};
}

Moments ComputeMoments(std::span<const double> x) {
  const double n = static_cast<double>(x.size());
  const double mean = std::accumulate(x.begin(), x.end(), 0.0) / n;
  double ss = 0;
  for (double v : x) ss += (v - mean) * (v - mean);
  return {mean, std::sqrt(ss / n)};
}

// SdFloor for data of standard deviation `sd`.
double FloorForSd(const EmOptions& o, double sd) { return std::max(o.min_sd_absolute, o.min_sd_fraction * sd); }

// The parameters of a k-component mixture.
struct EmParams {
  Eigen::ArrayXd weight, mean, sd;
};

// The support points one EM run works on: values (count 1, within-bin variance 0) or
// equal-count bins (count c_b, mean m_b, within-bin variance v_b), whose values' expected
// log-density under N(m, s) is log N(m_b; m, s) - v_b / (2 s^2).
struct EmSupport {
  Eigen::Map<const Eigen::ArrayXd> x, c, v;
  double n_values;
  double sd_floor;
};

// Scratch arrays of one EM run, allocated once (large temporaries per step cost page faults).
struct EmScratch {
  Eigen::ArrayXXd resp;          // B x k count-weighted responsibilities
  Eigen::ArrayXd top, total;     // B
  std::vector<double> pass;      // internal::EmResponsibilityPass's blocks
  Eigen::ArrayXd offset, scale, weight_sum, moment_sum, squares;  // k
};

// One plain EM step: the log-likelihood of the support points under `p` (for bins, of the
// summary; the caller computes the raw one), and the E and M steps from `p` into `next`, the
// E step and the M step's weight and moment sums fused in one pass (em_kernels.h).
// An empty component (support < 1e-12) keeps its place with a negligible weight.
double EmStep(const EmSupport& s, const EmParams& p, EmParams* next, EmScratch* scratch) {
  const auto k = p.mean.size();
  const auto B = s.x.size();
  EmScratch& sc = *scratch;
  sc.resp.resize(B, k);
  sc.top.resize(B);
  sc.total.resize(B);
  sc.pass.resize(internal::EmPassScratchSize(static_cast<int>(k)));
  sc.offset.resize(k);
  sc.scale.resize(k);
  sc.weight_sum.resize(k);
  sc.moment_sum.resize(k);
  sc.squares.resize(k);
  for (Eigen::Index j = 0; j < k; ++j) {
    sc.offset[j] = std::log(p.weight[j]) - std::log(p.sd[j]) - 0.5 * std::log(2.0 * std::numbers::pi);
    sc.scale[j] = 0.5 / (p.sd[j] * p.sd[j]);
  }
  double ll = 0;
  const internal::EmPassInput in{.n = static_cast<std::size_t>(B), .x = s.x.data(), .count = s.c.data(), .within = s.v.data(),
                                 .k = static_cast<int>(k), .offset = sc.offset.data(), .mean = p.mean.data(),
                                 .scale = sc.scale.data()};
  const internal::EmPassOutput out{.top = sc.top.data(), .total = sc.total.data(), .resp = sc.resp.data(),
                                   .weight_sum = sc.weight_sum.data(), .moment_sum = sc.moment_sum.data(),
                                   .log_likelihood = &ll};
  internal::EmResponsibilityPass(in, out, sc.pass.data());
  next->weight.resize(k);
  next->mean.resize(k);
  next->sd.resize(k);
  // The new means first (an empty component keeps its own), then every component's squares.
  for (Eigen::Index j = 0; j < k; ++j) {
    const double nk = sc.weight_sum[j];
    next->mean[j] = nk < 1e-12 ? p.mean[j] : sc.moment_sum[j] / nk;
  }
  internal::WeightedSquareSums(in.n, in.k, sc.resp.data(), in.x, in.within, next->mean.data(),
                               sc.squares.data());
  for (Eigen::Index j = 0; j < k; ++j) {
    const double nk = sc.weight_sum[j];
    if (nk < 1e-12) {
      next->weight[j] = 1e-300;
      next->sd[j] = p.sd[j];
      continue;
    }
    next->sd[j] = std::max(std::sqrt(sc.squares[j] / nk), s.sd_floor);
    next->weight[j] = nk / s.n_values;
  }
  return ll;
}

// The unconstrained coordinates SQUAREM extrapolates in: log weight, mean, log sd.
Eigen::ArrayXd ToCoordinates(const EmParams& p) {
  const auto k = p.mean.size();
  Eigen::ArrayXd phi(3 * k);
  phi << p.weight.log(), p.mean, p.sd.log();
  return phi;
}

EmParams FromCoordinates(const Eigen::ArrayXd& phi, double sd_floor) {
  const auto k = phi.size() / 3;
  EmParams p;
  p.weight = phi.head(k).max(std::log(1e-300)).exp();
  p.weight /= p.weight.sum();
  p.weight = p.weight.max(1e-300);
  p.mean = phi.segment(k, k);
  p.sd = phi.tail(k).exp().max(sd_floor);
  return p;
}

// One EM run from initial means, accelerated by SQUAREM (Varadhan & Roland, Scand. J. Stat.
// 35, 2008, scheme S3): from theta, two plain steps theta1 = F(theta), theta2 = F(theta1), the
// extrapolation theta' = theta + 2 a r + a^2 v (r = theta1 - theta, v = theta2 - 2 theta1 +
// theta, a = |r| / |v| within [1, step_max], in log-weight / mean / log-sd coordinates) and one
// stabilising step F(theta'), accepted only when theta' is at least as likely as theta (else
// theta2); the log-likelihood at the start of each cycle never decreases. The fixed points are plain EM's and so is the
// stopping rule: a plain step that changes the log-likelihood by at most tolerance x n ends the
// run at that step's result. Each step counts as one of max_iterations.
EmResult RunEm(const EmOptions& o, const EmSupport& s, std::vector<double> means, double data_sd, EmScratch* scratch) {
  const auto k = static_cast<Eigen::Index>(means.size());
  EmParams theta;
  theta.mean = Eigen::Map<const Eigen::ArrayXd>(means.data(), k);
  theta.sd = Eigen::ArrayXd::Constant(k, std::max(data_sd / static_cast<double>(k), s.sd_floor));
  theta.weight = Eigen::ArrayXd::Constant(k, 1.0 / static_cast<double>(k));
  EmScratch& resp = *scratch;
  EmParams theta1, theta2, theta3;
  EmResult r;
  const double tolerance = o.tolerance * s.n_values;
  int steps = 0;
  double ll = -INFINITY;
  auto finish = [&](const EmParams& p, double p_ll, bool converged) {
    r.iterations = steps;
    r.converged = converged;
    r.log_likelihood = p_ll;
    GaussianMixture g;
    for (Eigen::Index j = 0; j < k; ++j) {
      // A component that lost all support carries no information: drop it.
      if (p.weight[j] >= 1e-12) g.components.push_back({p.weight[j], p.mean[j], p.sd[j]});
    }
    double sum = 0;
    for (const auto& comp : g.components) sum += comp.weight;
    for (auto& comp : g.components) comp.weight /= sum;
    g.SortByMean();
    r.mixture = std::move(g);
    return r;
  };
  const bool accelerate = o.acceleration == EmAcceleration::kSquarem;
  // The largest extrapolation, grown fourfold after a full-length jump is accepted and shrunk
  // after one fails (the step-length control of the authors' SQUAREM package).
  double step_max = 1.0;
  ll = EmStep(s, theta, &theta1, &resp);
  ++steps;
  while (true) {
    // Out of steps: the last M step's result with the log-likelihood before it, as plain EM
    // has always reported.
    if (steps >= o.max_iterations) return finish(theta1, ll, false);
    const double ll1 = EmStep(s, theta1, &theta2, &resp);
    ++steps;
    if (std::abs(ll1 - ll) <= tolerance) return finish(theta1, ll1, true);
    if (!accelerate || steps + 1 >= o.max_iterations) {
      theta = std::move(theta1);
      theta1 = std::move(theta2);
      ll = ll1;
      continue;
    }
    const Eigen::ArrayXd phi = ToCoordinates(theta), phi1 = ToCoordinates(theta1), phi2 = ToCoordinates(theta2);
    const Eigen::ArrayXd step = phi1 - phi, curve = phi2 - 2.0 * phi1 + phi;
    const double curve_norm = std::sqrt(curve.square().sum());
    double alpha = curve_norm > 0 ? std::sqrt(step.square().sum()) / curve_norm : 1.0;
    alpha = std::clamp(alpha, 1.0, step_max);
    const EmParams jump = FromCoordinates(phi + 2.0 * alpha * step + alpha * alpha * curve, s.sd_floor);
    const double ll_jump = EmStep(s, jump, &theta3, &resp);
    ++steps;
    if (std::isfinite(ll_jump) && ll_jump >= ll) {
      if (alpha == step_max) step_max *= 4.0;
      theta = jump;
      theta1 = std::move(theta3);
      ll = ll_jump;
    } else {  // the jump overshot: continue from theta2, whose first step is due
      if (alpha == step_max) step_max = std::max(1.0, step_max / 4.0);
      theta = std::move(theta2);
      ll = EmStep(s, theta, &theta1, &resp);
      ++steps;
      if (std::abs(ll - ll1) <= tolerance) return finish(theta, ll, true);
    }
  }
}

// The initial means of start `start` of k components: the first at evenly spaced quantiles of
// `sorted`, the others k-means++-style: each next mean drawn from `points` with probability
// proportional to the squared distance from the nearest chosen one times the point's count.
std::vector<double> StartMeans(std::span<const double> points, std::span<const double> counts, std::span<const double> sorted,
                               int k, std::size_t start, std::mt19937_64* rng) {
  std::vector<double> means;
  if (start == 0) {
    for (int j = 0; j < k; ++j) {
      means.push_back(sorted[static_cast<std::size_t>((j + 0.5) / k * static_cast<double>(sorted.size()))]);
    }
    return means;
  }
  std::uniform_int_distribution<std::size_t> pick(0, points.size() - 1);
  means.push_back(points[pick(*rng)]);
  std::vector<double> d2(points.size());
  while (static_cast<int>(means.size()) < k) {
    double total = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      double d = INFINITY;
      for (double m : means) d = std::min(d, (points[i] - m) * (points[i] - m));
      total += (d2[i] = d * counts[i]);
    }
    if (total <= 0) {
      means.push_back(points[pick(*rng)]);
      continue;
    }
    std::uniform_real_distribution<double> u(0.0, total);
    double target = u(*rng), acc = 0;
    std::size_t i = 0;
    for (; i + 1 < points.size(); ++i) {
      acc += d2[i];
      if (acc >= target) break;
    }
    means.push_back(points[i]);
  }
  return means;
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

double SdFloor(const EmOptions& o, std::span<const double> data) { return FloorForSd(o, ComputeMoments(data).sd); }

EmResult FitGaussianMixtureEm(const EmOptions& o, std::span<const double> x, int k) {
  std::vector<double> sorted(x.begin(), x.end());
  internal::SortDoubles(sorted);
  return FitGaussianMixtureEm(o, x, sorted, k);
}

EmResult FitGaussianMixtureEm(const EmOptions& o, std::span<const double> x, std::span<const double> sorted, int k) {
  const int ks[] = {k};
  return std::move(FitGaussianMixturesEm(o, x, sorted, ks, 1).front());
}

std::vector<EmResult> FitGaussianMixturesEm(const EmOptions& o, std::span<const double> x, std::span<const double> sorted,
                                            std::span<const int> ks, int num_threads) {
  std::string error;
  if (!o.IsValid(&error)) throw Error("gmm: " + error);
  FBM_CHECK(!x.empty() && num_threads >= 0);
  for (int k : ks) FBM_CHECK(k >= 1 && static_cast<std::size_t>(k) <= x.size());
  FBM_CHECK(sorted.size() == x.size() && std::is_sorted(sorted.begin(), sorted.end()));
  const Moments mom = ComputeMoments(x);
  const double floor = FloorForSd(o, mom.sd);
  const bool binned = o.max_support_points > 0 && x.size() > static_cast<std::size_t>(o.max_support_points);
  ValueBins bins;
  if (binned) bins = EqualCountBins(sorted, o.max_support_points);
  const double n = static_cast<double>(x.size());
  std::vector<double> ones, zeros;
  if (!binned) ones.assign(x.size(), 1.0), zeros.assign(x.size(), 0.0);
  const EmSupport sup = binned ? EmSupport{Map(bins.mean), Map(bins.count), Map(bins.within), n, floor}
                               : EmSupport{Map(x), Map(ones), Map(zeros), n, floor};
  // The runs of every start of every k, the largest k first, shared out one at a time. Each k's
  // starts draw their means from one generator in turn: a start's job draws its predecessors'
  // again, so that no job waits for another.
  const auto starts = static_cast<std::size_t>(o.num_starts);
  std::vector<std::size_t> order(ks.size() * starts);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return ks[a / starts] > ks[b / starts]; });
  std::vector<EmResult> runs(order.size());
  const int threads = std::min(num_threads > 0 ? num_threads : internal::HardwareThreads(), static_cast<int>(runs.size()));
  std::vector<EmScratch> scratch(static_cast<std::size_t>(std::max(1, threads)));
  const std::span<const double> points = binned ? std::span<const double>(bins.mean) : x;
  const std::span<const double> counts = binned ? std::span<const double>(bins.count) : std::span<const double>(ones);
  internal::ParallelForEachJobOnWorkers(order.size(), [&](std::size_t job, int worker) {
    const std::size_t run = order[job], start = run % starts;
    const int k = ks[run / starts];
    std::mt19937_64 rng(o.seed);
    std::vector<double> means;
    for (std::size_t s = 0; s <= start; ++s) means = StartMeans(points, counts, sorted, k, s, &rng);
    runs[run] = RunEm(o, sup, std::move(means), mom.sd, &scratch[static_cast<std::size_t>(worker)]);
  }, static_cast<unsigned>(threads));
  // Each k's best start (the first of the most likely), and for bins the raw values' likelihood:
  // on the threads from 16 384 values (below, starting them costs more than it saves).
  std::vector<EmResult> best(ks.size());
  internal::ParallelForEachJob(ks.size(), [&](std::size_t i) {
    EmResult& b = best[i];
    b.log_likelihood = -INFINITY;
    for (std::size_t start = 0; start < starts; ++start) {
      EmResult& r = runs[i * starts + start];
      if (r.log_likelihood > b.log_likelihood) b = std::move(r);
    }
    b.num_support_points = static_cast<int>(binned ? bins.mean.size() : x.size());
    if (binned) b.log_likelihood = b.mixture.LogLikelihood(x);
  }, static_cast<unsigned>(binned && x.size() >= 16384 ? threads : 1));
  return best;
}

}  // namespace fbm
