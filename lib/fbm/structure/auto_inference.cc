#include "fbm/structure/auto_inference.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <tuple>

#include <boost/math/distributions/normal.hpp>

#include "fbm/core/error.h"
#include "fbm/core/internal/parallel.h"
#include "fbm/core/spanning_tree.h"
#include "fbm/structure/joint_residual.h"

namespace fbm {
namespace {

// Parts a part's joint is looked for among: its nearest by R^E. A part's neighbours in the body
// are among its nearest (they share a joint, whose markers keep their distance); 6 covers a
// thorax with its neck, two arms, pelvis and clavicles.
constexpr int kJointCandidates = 6;

// The expected P_lo..P_hi range of a normal variable of unit sd.
double NormalRangeFactor(double low_percent, double high_percent) {
  const boost::math::normal n;
  auto z = [&](double p) { return boost::math::quantile(n, std::clamp(p / 100.0, 1e-12, 1.0 - 1e-12)); };
  return z(high_percent) - z(low_percent);
}

// Union-find over n items; each set is named by its root.
struct DisjointSets {
  explicit DisjointSets(int n) : root(static_cast<std::size_t>(n)) { std::iota(root.begin(), root.end(), 0); }
  int Find(int x) {
    while (root[x] != x) x = root[x] = root[root[x]];
    return x;
  }
  void Join(int keep, int other) { root[Find(other)] = Find(keep); }
  std::vector<int> root;
};

// For each part, the mean over its markers of their smallest known R^E to the other part; NaN
// when no marker of it has a known R^E to the other.
Eigen::MatrixXd MeanNearestRange(const std::vector<std::vector<int>>& parts, const Eigen::MatrixXd& range) {
  const int G = static_cast<int>(parts.size());
  Eigen::MatrixXd n = Eigen::MatrixXd::Constant(G, G, NAN);
  for (int g = 0; g < G; ++g) {
    for (int h = 0; h < G; ++h) {
      if (g == h) continue;
      double sum = 0;
      int count = 0;
      for (int a : parts[g]) {
        double nearest = INFINITY;
        for (int b : parts[h]) {
          if (!std::isnan(range(a, b))) nearest = std::min(nearest, range(a, b));
        }
        if (std::isfinite(nearest)) sum += nearest, ++count;
      }
      if (count > 0) n(g, h) = sum / count;
    }
  }
  return n;
}

// Step 6: markers of a part that are one rigid body with a neighbouring part in the tree. Returns
// the axis markers (sorted) and assigns each by `rule` (a part keeps at least one marker).
std::vector<int> FindAxisMarkers(const RigidPartModel& model, AxisAssignment rule, std::vector<std::vector<int>>* parts,
                                 const std::vector<int>& parent) {
  const int G = static_cast<int>(parts->size());
  auto cost = [&](int m, const std::vector<int>& part) {
    std::vector<int> rest;
    for (int x : part) {
      if (x != m) rest.push_back(x);
    }
    return rest.empty() ? std::numeric_limits<double>::infinity() : model.MergeCost({m}, rest);
  };
  std::vector<int> axis;
  std::vector<std::tuple<int, int, int>> moves;  // marker, from, to
  for (int g = 0; g < G; ++g) {
    const int p = parent[g];
    if (p < 0) continue;
    for (const auto& [own, other] : {std::pair{g, p}, std::pair{p, g}}) {
      if ((*parts)[own].size() < 2) continue;
      for (int m : (*parts)[own]) {
        const double to_other = cost(m, (*parts)[other]);
        if (!(to_other <= 1.0)) continue;
        axis.push_back(m);
        const bool move = rule == AxisAssignment::kParent ? other == p : to_other < cost(m, (*parts)[own]);
        if (move) moves.push_back({m, own, other});
      }
    }
  }
  for (const auto& [m, from, to] : moves) {
    auto& own = (*parts)[from];
    const auto it = std::find(own.begin(), own.end(), m);
    if (own.size() < 2 || it == own.end()) continue;
    own.erase(it);
    (*parts)[to].push_back(m);
  }
  std::sort(axis.begin(), axis.end());
  axis.erase(std::unique(axis.begin(), axis.end()), axis.end());
  return axis;
}

}  // namespace

std::vector<int> FindComputedPoints(const AutoOptions& options, const Eigen::MatrixXd& RE) {
  const int M = static_cast<int>(RE.rows());
  std::vector<int> follows(M, -1);
  if (!(options.computed_max_range_mm > 0)) return follows;
  // Components of the graph of exact pairs; each keeps its first point in file order.
  DisjointSets sets(M);
  for (int a = 0; a < M; ++a) {
    for (int b = a + 1; b < M; ++b) {
      if (RE(a, b) <= options.computed_max_range_mm) sets.Join(std::min(sets.Find(a), sets.Find(b)), b);  // NaN: never
    }
  }
  // A point is in an exact pair when it follows another or another follows it.
  std::vector<char> exact(M, 0);
  for (int m = 0; m < M; ++m) {
    if (sets.Find(m) != m) follows[m] = sets.Find(m), exact[m] = exact[follows[m]] = 1;
  }
  const int measured = static_cast<int>(std::count(exact.begin(), exact.end(), 0));
  // Mostly exact distances: a noise-free (synthetic) capture, not model outputs among markers.
  if (measured < std::max(3.0, 0.1 * M)) std::fill(follows.begin(), follows.end(), -1);
  return follows;
}

Eigen::MatrixXd JointCosts(const Trajectories& t, const std::vector<std::vector<int>>& parts, const Eigen::MatrixXd& range,
                           double range_sd_factor, int candidates, int num_threads) {
  const int G = static_cast<int>(parts.size());
  const Eigen::MatrixXd nearest = MeanNearestRange(parts, range);
  // Candidate pairs: each part's `candidates` nearest (symmetric), in order of the pair.
  std::vector<std::vector<char>> wanted(G, std::vector<char>(G, 0));
  for (int g = 0; g < G; ++g) {
    std::vector<std::pair<double, int>> order;
    for (int h = 0; h < G; ++h) {
      if (h != g && !std::isnan(nearest(g, h))) order.push_back({0.5 * (nearest(g, h) + nearest(h, g)), h});
    }
    std::sort(order.begin(), order.end());
    for (std::size_t c = 0; c < order.size() && static_cast<int>(c) < candidates; ++c) {
      wanted[g][order[c].second] = wanted[order[c].second][g] = 1;
    }
  }
  const unsigned threads = num_threads > 0 ? static_cast<unsigned>(num_threads) : 0u;
  std::vector<ClusterPoses> poses(G);
  internal::ParallelForEachJob(static_cast<std::size_t>(G), [&](std::size_t g) {
    if (parts[g].size() >= 3) poses[g] = ComputeClusterPoses(t, parts[g]);
  }, threads);
  std::vector<std::pair<int, int>> pairs;
  for (int g = 0; g < G; ++g) {
    for (int h = g + 1; h < G; ++h) {
      if (wanted[g][h]) pairs.push_back({g, h});
    }
  }
  std::vector<double> cost(pairs.size(), std::numeric_limits<double>::infinity());
  internal::ParallelForEachJob(pairs.size(), [&](std::size_t j) {
    const auto [g, h] = pairs[j];
    double sum = 0;
    int n = 0;
    for (const auto& [frame, other] : {std::pair{g, h}, std::pair{h, g}}) {
      if (parts[frame].size() < 3) continue;
      const double r = ComputeJointResidual(t, poses[frame], parts[other]);
      if (std::isfinite(r)) sum += r, ++n;
    }
    if (n > 0) {
      cost[j] = sum / n;
      return;
    }
    double smallest = std::numeric_limits<double>::infinity();
    for (int a : parts[g]) {
      for (int b : parts[h]) {
        if (!std::isnan(range(a, b))) smallest = std::min(smallest, range(a, b));
      }
    }
    cost[j] = smallest / range_sd_factor;
  }, threads);
  Eigen::MatrixXd w = Eigen::MatrixXd::Constant(G, G, std::numeric_limits<double>::infinity());
  for (std::size_t j = 0; j < pairs.size(); ++j) w(pairs[j].first, pairs[j].second) = w(pairs[j].second, pairs[j].first) = cost[j];
  return w;
}

bool AutoOptions::IsValid(std::string* error) const {
  if (!noise.IsValid(error)) return false;
  if (!parts.IsValid(error)) return *error = "auto: " + *error, false;
  if (!(computed_max_range_mm >= 0) || !std::isfinite(computed_max_range_mm)) {
    *error = "auto: computed_max_range_mm must be finite and >= 0";
    return false;
  }
  if (!(capture_soft_tissue_factor >= 0) || !std::isfinite(capture_soft_tissue_factor)) {
    *error = "auto: capture_soft_tissue_factor must be finite and >= 0";
    return false;
  }
  if (!(min_valid_fraction >= 0 && min_valid_fraction <= 1)) {
    *error = "auto: min_valid_fraction must be in [0, 1]";
    return false;
  }
  return true;
}

nlohmann::json AutoOptions::ToJson() const {
  return {{"noise_difference_order", noise.difference_order},
          {"soft_tissue_mm", parts.soft_tissue_mm},
          {"soft_tissue_extreme_mm", parts.soft_tissue_extreme_mm},
          {"frame_percentile", parts.frame_percentile},
          {"max_frames", parts.max_frames},
          {"candidates", parts.candidates},
          {"capture_soft_tissue_factor", capture_soft_tissue_factor},
          {"axis_assignment", axis_assignment == AxisAssignment::kBestFit ? "best-fit" : "parent"},
          {"min_valid_fraction", min_valid_fraction},
          {"computed_max_range_mm", computed_max_range_mm}};
}

void InferAutoStructure(const AutoOptions& options, const PairwiseRangeOptions& range_options, const Trajectories& t,
                        const PairwiseRanges& ranges, const TdcbResult& tdcb, FbmModel* model) {
  std::string error;
  if (!options.IsValid(&error)) throw Error(error);
  const int M = t.NumMarkers();
  const Eigen::MatrixXd& RE = ranges.distance_range;

  // 1. Computed points.
  const std::vector<int> follows = FindComputedPoints(options, RE);
  model->computed.clear();
  std::vector<int> measured;
  for (int m = 0; m < M; ++m) (follows[m] >= 0 ? model->computed : measured).push_back(m);

  // 2. Noise.
  MarkerNoiseOptions noise_options = options.noise;
  noise_options.num_threads = range_options.num_threads;
  const MarkerNoise noise = EstimateMarkerNoise(noise_options, t);
  model->marker_noise_mm = noise.sigma_mm;

  // 3. Parts.
  RigidPartsOptions part_options = options.parts;
  if (part_options.num_threads == 0) part_options.num_threads = range_options.num_threads;
  RigidPartModel part_model(part_options, t, noise.sigma_mm);
  RigidPartsResult found = ComputeRigidParts(part_options, part_model, RE, measured);
  // The capture's own soft tissue, when asked for: the parts found, refound with tau lowered to
  // `capture_soft_tissue_factor` times their own residual level.
  const double level = WithinPartLevelMm(part_model, found.parts, part_options.frame_percentile);
  const double c = options.capture_soft_tissue_factor;
  if (c > 0 && std::isfinite(level) && c * level < part_options.soft_tissue_mm) {
    const double scale = c * level / part_options.soft_tissue_mm;
    part_options.soft_tissue_mm *= scale;
    part_options.soft_tissue_extreme_mm *= scale;
    part_model = RigidPartModel(part_options, t, noise.sigma_mm);
    found = ComputeRigidParts(part_options, part_model, RE, measured);
  }

  // 4. Unassigned: lone markers seen briefly or with no known pair.
  std::vector<std::vector<int>> parts;
  model->unassigned.clear();
  for (const auto& part : found.parts) {
    bool lone = false;
    if (part.size() == 1) {
      const int m = part[0];
      bool known = false;
      for (int b : measured) known = known || (b != m && !std::isnan(RE(m, b)));
      lone = !known || t.NumValid(m) < options.min_valid_fraction * t.NumFrames();
    }
    if (lone) {
      model->unassigned.push_back(part[0]);
    } else {
      parts.push_back(part);
    }
  }
  if (parts.empty()) {  // every marker alone and brief: they are the body all the same
    for (int m : model->unassigned) parts.push_back({m});
    model->unassigned.clear();
  }

  // 5. Tree, rooted at the part of the TDCB peak marker (else of the first marker in TDCB order
  //    that is in a part).
  const double sd_factor = NormalRangeFactor(range_options.distance_low_percent, range_options.distance_high_percent);
  auto tree = [&](const std::vector<std::vector<int>>& p, Eigen::MatrixXd* costs) {
    *costs = JointCosts(t, p, RE, sd_factor, kJointCandidates, part_options.num_threads);
    int root = -1;
    for (int m : tdcb.order) {
      for (int g = 0; g < static_cast<int>(p.size()) && root < 0; ++g) {
        if (std::find(p[g].begin(), p[g].end(), m) != p[g].end()) root = g;
      }
      if (root >= 0) break;
    }
    root = std::max(root, 0);
    // Parts no joint cost reaches (no candidate pair) hang from the root.
    std::vector<int> parents = MinimumSpanningForest(*costs, root).parent;
    for (int g = 0; g < static_cast<int>(p.size()); ++g) {
      if (g != root && parents[g] < 0) parents[g] = root;
    }
    return std::pair{root, parents};
  };
  Eigen::MatrixXd costs;
  auto [root, parent] = tree(parts, &costs);

  // 6. Axis markers go to the parent of their two parts.
  model->axis_markers = FindAxisMarkers(part_model, options.axis_assignment, &parts, parent);

  // Groups in TDCB order, markers in TDCB order.
  std::vector<int> rank(M, M);
  for (int k = 0; k < static_cast<int>(tdcb.order.size()); ++k) rank[tdcb.order[k]] = k;
  for (auto& p : parts) std::sort(p.begin(), p.end(), [&](int a, int b) { return rank[a] != rank[b] ? rank[a] < rank[b] : a < b; });
  const int G = static_cast<int>(parts.size());
  std::vector<int> order(G);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return rank[parts[a][0]] != rank[parts[b][0]] ? rank[parts[a][0]] < rank[parts[b][0]] : parts[a][0] < parts[b][0];
  });
  std::vector<int> id_of(G);
  for (int k = 0; k < G; ++k) id_of[order[k]] = k;
  model->groups.clear();
  nlohmann::json links = nlohmann::json::array();
  for (int k = 0; k < G; ++k) {
    const int g = order[k];
    const int p = parent[g] < 0 ? -1 : id_of[parent[g]];
    model->groups.push_back({k, parts[g], parts[g].front(), p, {}});
    if (parent[g] >= 0) links.push_back({{"group", k}, {"parent", p}, {"joint_cost_mm", costs(g, parent[g])}});
  }
  model->root_group = id_of[root];

  // Computed points ride with the point they keep their distance to, after the group's own
  // markers (they decide nothing).
  for (int m : model->computed) {
    const int g = model->GroupOf(follows[m]);
    if (g >= 0) {
      model->groups[g].markers.push_back(m);
    } else {
      model->unassigned.push_back(m);
    }
  }
  std::sort(model->unassigned.begin(), model->unassigned.end());
  if (!model->computed.empty()) {
    model->notes.push_back(std::to_string(model->computed.size()) +
                           " points are computed, not measured (model outputs such as segment origins or joint centres: "
                           "their distance to an earlier point of the file stays within a hundredth of a millimetre); "
                           "they take that point's group and decide nothing");
  }
  if (!model->unassigned.empty()) {
    model->notes.push_back(std::to_string(model->unassigned.size()) +
                           " markers belong to no body part (alone, and seen in few frames or with no known pair)");
  }
  model->decisions = {{"marker_noise_median_mm", std::isfinite(noise.median_sigma_mm) ? nlohmann::json(noise.median_sigma_mm)
                                                                                      : nlohmann::json(nullptr)},
                      {"computed_points", model->computed.size()},
                      {"merges", found.merge_costs.size()},
                      {"merge_costs", found.merge_costs},
                      {"parts", found.parts.size()},
                      {"within_part_level_mm", std::isfinite(level) ? nlohmann::json(level) : nlohmann::json(nullptr)},
                      {"soft_tissue_mm", part_options.soft_tissue_mm},
                      {"links", links},
                      {"axis_markers", model->axis_markers.size()},
                      {"options", options.ToJson()}};
}

}  // namespace fbm
