#include "fbm/structure/rigid_parts.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <queue>
#include <set>
#include <tuple>

#include "fbm/core/error.h"
#include "fbm/core/internal/parallel.h"
#include "fbm/stats/quantile.h"
#include "fbm/stats/rigid_fit.h"

namespace fbm {
namespace {

constexpr int kMinFrames = 20;          // frames a merge cost needs, as the pairwise ranges

// The frame percentile of soft tissue's extremes (RigidPartsOptions::soft_tissue_extreme_mm).
constexpr double kExtremePercentile = 99.0;

int Dof(int n) { return n >= 3 ? 3 * n - 6 : (n == 2 ? 1 : 0); }

// One frame's weighted rigid fit of `shape` (the markers' places) to `x`, over the markers with
// use[i]: the rotation and the centroids, so that x_i ~ R (p_i - pc) + xc.
struct FramePose {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  Eigen::Vector3d pc = Eigen::Vector3d::Zero(), xc = Eigen::Vector3d::Zero();
  int n = 0;
};

FramePose FitFrame(const std::vector<Eigen::Vector3d>& shape, const std::vector<Eigen::Vector3d>& x,
                   const std::vector<char>& use, const std::vector<double>& w) {
  FramePose pose;
  double sw = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!use[i]) continue;
    pose.pc += w[i] * shape[i];
    pose.xc += w[i] * x[i];
    sw += w[i];
    ++pose.n;
  }
  if (pose.n == 0) return pose;
  pose.pc /= sw;
  pose.xc /= sw;
  if (pose.n == 1) return pose;
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (use[i]) m += w[i] * (x[i] - pose.xc) * (shape[i] - pose.pc).transpose();
  }
  pose.r = NearestRotation(m);
  return pose;
}

// The markers of both parts, in increasing order (each part's are).
std::vector<int> Union(const std::vector<int>& a, const std::vector<int>& b) {
  std::vector<int> u;
  std::merge(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(u));
  return u;
}

}  // namespace

bool RigidPartsOptions::IsValid(std::string* error) const {
  if (!(soft_tissue_mm > 0) || !std::isfinite(soft_tissue_mm)) return *error = "soft_tissue_mm must be > 0", false;
  if (!(frame_percentile > 0 && frame_percentile <= 100)) return *error = "frame_percentile must be in (0, 100]", false;
  if (!(soft_tissue_extreme_mm == 0 || soft_tissue_extreme_mm >= soft_tissue_mm) || !std::isfinite(soft_tissue_extreme_mm)) {
    return *error = "soft_tissue_extreme_mm must be 0 or at least soft_tissue_mm", false;
  }
  if (max_frames < kMinFrames) return *error = "max_frames must be >= 20", false;
  if (candidates < 1) return *error = "candidates must be >= 1", false;
  if (num_threads < 0) return *error = "num_threads must be >= 0", false;
  return true;
}

RigidPartModel::RigidPartModel(const RigidPartsOptions& options, const Trajectories& t, const std::vector<double>& sigma)
    : options_(options) {
  const int F = t.NumFrames();
  const int n = std::min(F, options.max_frames);
  for (int k = 0; k < n; ++k) frames_.push_back(static_cast<int>(static_cast<long long>(k) * F / n));
  std::vector<double> known;
  for (double s : sigma) {
    if (std::isfinite(s)) known.push_back(s);
  }
  const double typical = known.empty() ? 0.0 : Percentile(known, 50.0);
  const double tau2 = options.soft_tissue_mm * options.soft_tissue_mm;
  const std::size_t K = frames_.size();
  grid_.resize(static_cast<std::size_t>(t.NumMarkers()) * K);
  seen_.assign(static_cast<std::size_t>(t.NumMarkers()) * K, 0);
  for (int m = 0; m < t.NumMarkers(); ++m) {
    const double s = m < static_cast<int>(sigma.size()) && std::isfinite(sigma[m]) ? sigma[m] : typical;
    variance_.push_back(s * s + tau2);
    const float* p = t.MarkerData(m);
    const std::uint8_t* v = t.MarkerValidity(m);
    for (std::size_t k = 0; k < K; ++k) {
      const int f = frames_[k];
      if (!v[f]) continue;
      seen_[m * K + k] = 1;
      grid_[m * K + k] = Eigen::Vector3d(p[3 * f], p[3 * f + 1], p[3 * f + 2]);
    }
  }
}

RigidPartModel::Fit RigidPartModel::FitPart(const std::vector<int>& markers) const {
  const std::size_t K = frames_.size();
  const int n = static_cast<int>(markers.size());
  Fit fit{std::vector<double>(K, 0.0), std::vector<int>(K, 0)};
  std::vector<const Eigen::Vector3d*> x(n);
  std::vector<const std::uint8_t*> valid(n);
  std::vector<double> w(n);
  for (int i = 0; i < n; ++i) {
    x[i] = &grid_[markers[i] * K];
    valid[i] = &seen_[markers[i] * K];
    w[i] = 1.0 / variance_[markers[i]];
    for (std::size_t k = 0; k < K; ++k) fit.seen[k] += valid[i][k];
  }
  if (n < 2 || K == 0) return fit;
  if (n == 2) {
    // Two markers: the fit aligns their direction, and the residual is along it: w1 w2 / (w1 + w2)
    // (d_t - d)^2, d_t their distance and d the shape's, the mean of d_t (the least-squares shape).
    double sum = 0;
    int count = 0;
    std::vector<double> d(K, 0.0);
    for (std::size_t k = 0; k < K; ++k) {
      if (valid[0][k] && valid[1][k]) d[k] = (x[0][k] - x[1][k]).norm(), sum += d[k], ++count;
    }
    const double mean = count > 0 ? sum / count : 0.0, weight = w[0] * w[1] / (w[0] + w[1]);
    for (std::size_t k = 0; k < K; ++k) {
      if (valid[0][k] && valid[1][k]) fit.rss[k] = weight * (d[k] - mean) * (d[k] - mean);
    }
    return fit;
  }
  // The shape starts from the frame that sees the most markers (the first of those).
  const std::size_t start = static_cast<std::size_t>(std::max_element(fit.seen.begin(), fit.seen.end()) - fit.seen.begin());
  std::vector<Eigen::Vector3d> shape(n, Eigen::Vector3d::Zero()), frame(n);
  std::vector<char> placed(n), use(n);
  for (int i = 0; i < n; ++i) placed[i] = valid[i][start], shape[i] = x[i][start];
  auto pose_in = [&](std::size_t k) {
    for (int i = 0; i < n; ++i) use[i] = valid[i][k] && placed[i], frame[i] = x[i][k];
    return FitFrame(shape, frame, use, w);
  };
  // One round of the generalised Procrustes mean (each marker's mean place in the fitted frames),
  // then the residuals of the fits to that shape.
  std::vector<Eigen::Vector3d> sum(n, Eigen::Vector3d::Zero());
  std::vector<int> count(n, 0);
  for (std::size_t k = 0; k < K; ++k) {
    const FramePose pose = pose_in(k);
    if (pose.n == 0) continue;
    for (int i = 0; i < n; ++i) {
      if (!valid[i][k]) continue;
      sum[i] += pose.r.transpose() * (x[i][k] - pose.xc) + pose.pc;
      ++count[i];
    }
  }
  for (int i = 0; i < n; ++i) {
    if (count[i] > 0) shape[i] = sum[i] / count[i], placed[i] = 1;
  }
  for (std::size_t k = 0; k < K; ++k) {
    const FramePose pose = pose_in(k);
    double rss = 0;
    for (int i = 0; i < n; ++i) {
      if (use[i]) rss += w[i] * (pose.r * (shape[i] - pose.pc) - (x[i][k] - pose.xc)).squaredNorm();
    }
    fit.rss[k] = rss;
    fit.seen[k] = pose.n;
  }
  return fit;
}

double RigidPartModel::MergeCost(const Fit& a, const Fit& b, const Fit& ab) const {
  std::vector<double> z;
  z.reserve(frames_.size());
  for (std::size_t k = 0; k < frames_.size(); ++k) {
    const int na = a.seen[k], nb = b.seen[k];
    if (na < 1 || nb < 1) continue;
    const int dof = Dof(na + nb) - Dof(na) - Dof(nb);
    z.push_back(std::max(0.0, ab.rss[k] - a.rss[k] - b.rss[k]) / dof);
  }
  if (static_cast<int>(z.size()) < kMinFrames) return std::numeric_limits<double>::infinity();
  const double typical = Percentile(z, options_.frame_percentile);
  if (!(options_.soft_tissue_extreme_mm > 0)) return typical;
  const double f = options_.soft_tissue_extreme_mm / options_.soft_tissue_mm;
  return std::max(typical, Percentile(z, kExtremePercentile) / (f * f));
}

double RigidPartModel::MergeCost(const std::vector<int>& a, const std::vector<int>& b) const {
  std::vector<int> sa = a, sb = b;
  std::sort(sa.begin(), sa.end());
  std::sort(sb.begin(), sb.end());
  return MergeCost(FitPart(sa), FitPart(sb), FitPart(Union(sa, sb)));
}

double WithinPartLevelMm(const RigidPartModel& model, const std::vector<std::vector<int>>& parts, double percentile) {
  std::vector<double> levels;
  std::vector<double> per_frame;
  for (const auto& part : parts) {
    if (part.size() < 3) continue;
    const RigidPartModel::Fit fit = model.FitPart(part);
    double variance = 0;
    for (int m : part) variance += model.variance(m) / part.size();
    per_frame.clear();
    for (std::size_t k = 0; k < fit.rss.size(); ++k) {
      if (fit.seen[k] >= 3) per_frame.push_back(fit.rss[k] / Dof(fit.seen[k]) * variance);
    }
    if (static_cast<int>(per_frame.size()) >= kMinFrames) levels.push_back(std::sqrt(Percentile(per_frame, percentile)));
  }
  return levels.empty() ? NAN : Percentile(levels, 50.0);
}

RigidPartsResult ComputeRigidParts(const RigidPartsOptions& options, const RigidPartModel& model,
                                   const Eigen::MatrixXd& range, const std::vector<int>& markers) {
  std::string error;
  if (!options.IsValid(&error)) throw Error("rigid parts: " + error);
  const int n = static_cast<int>(markers.size());
  // Candidate marker pairs (positions in `markers`): each marker's nearest in R^E.
  std::vector<std::vector<int>> near(n);
  for (int i = 0; i < n; ++i) {
    std::vector<std::pair<double, int>> order;
    for (int j = 0; j < n; ++j) {
      const double r = range(markers[i], markers[j]);
      if (j != i && std::isfinite(r)) order.push_back({r, j});
    }
    const std::size_t keep = std::min<std::size_t>(order.size(), static_cast<std::size_t>(options.candidates));
    std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(keep), order.end());
    for (std::size_t c = 0; c < keep; ++c) {
      near[i].push_back(order[c].second);
      near[order[c].second].push_back(i);
    }
  }
  // Parts by id, each's markers sorted; a merge makes a new id.
  std::vector<std::vector<int>> parts;
  std::vector<RigidPartModel::Fit> fits;
  std::vector<char> alive;
  for (int m : markers) {
    parts.push_back({m});
    fits.push_back(model.FitPart(parts.back()));
    alive.push_back(1);
  }
  // Parts each part could merge with (cost at most 1). A merged part is tested against those of
  // its halves: a part that neither half is one body with is not one body with both.
  std::vector<std::set<int>> mergeable(n);
  using Entry = std::tuple<double, int, int>;  // cost, lower id, higher id
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  const unsigned threads = options.num_threads > 0 ? static_cast<unsigned>(options.num_threads) : 0u;
  auto push_costs = [&](const std::vector<std::pair<int, int>>& pairs) {
    std::vector<double> cost(pairs.size());
    internal::ParallelForEachJob(pairs.size(), [&](std::size_t j) {
      const auto [a, b] = pairs[j];
      cost[j] = model.MergeCost(fits[a], fits[b], model.FitPart(Union(parts[a], parts[b])));
    }, threads);
    for (std::size_t j = 0; j < pairs.size(); ++j) {
      if (!(cost[j] <= 1.0)) continue;
      queue.push({cost[j], pairs[j].first, pairs[j].second});
      mergeable[pairs[j].first].insert(pairs[j].second);
      mergeable[pairs[j].second].insert(pairs[j].first);
    }
  };
  {
    // The first parts are the markers themselves: the candidate marker pairs, each once.
    std::set<std::pair<int, int>> pairs;
    for (int i = 0; i < n; ++i) {
      for (int j : near[i]) pairs.insert({std::min(i, j), std::max(i, j)});
    }
    push_costs(std::vector<std::pair<int, int>>(pairs.begin(), pairs.end()));
  }
  RigidPartsResult result;
  while (!queue.empty()) {
    const auto [cost, a, b] = queue.top();
    queue.pop();
    if (!alive[a] || !alive[b]) continue;
    result.merge_costs.push_back(cost);
    const int id = static_cast<int>(parts.size());
    alive[a] = alive[b] = 0;
    parts.push_back(Union(parts[a], parts[b]));
    fits.push_back(model.FitPart(parts.back()));
    alive.push_back(1);
    std::set<int> next;
    for (int half : {a, b}) {
      for (int q : mergeable[half]) {
        if (alive[q]) next.insert(q);
      }
    }
    mergeable.emplace_back();
    std::vector<std::pair<int, int>> pairs;
    for (int q : next) pairs.push_back({q, id});
    push_costs(pairs);
  }
  for (std::size_t p = 0; p < parts.size(); ++p) {
    if (alive[p]) result.parts.push_back(parts[p]);
  }
  std::sort(result.parts.begin(), result.parts.end());
  return result;
}

}  // namespace fbm
