#include "fbm/structure/auto_inference.h"

#include <algorithm>
#include <optional>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <numeric>

#include <boost/math/distributions/normal.hpp>

#include "fbm/core/error.h"
#include "fbm/core/internal/parallel.h"
#include "fbm/structure/parent_votes.h"
#include "fbm/structure/range_threshold.h"
#include "fbm/structure/sibling_clusters.h"

namespace fbm {
namespace {

// The expected P_lo..P_hi range of a normal variable of unit sd.
double NormalRangeFactor(double low_percent, double high_percent) {
  const boost::math::normal n;
  auto z = [&](double p) { return boost::math::quantile(n, std::clamp(p / 100.0, 1e-12, 1.0 - 1e-12)); };
  return z(high_percent) - z(low_percent);
}

// Minimum spanning tree (Prim) of the groups under `weight` (infinite: no edge), rooted at
// `root`. Groups no edge reaches hang from the root.
std::vector<int> SpanningTreeParents(const Eigen::MatrixXd& weight, int root) {
  const int G = static_cast<int>(weight.rows());
  std::vector<int> parent(G, -1);
  std::vector<double> best(G, std::numeric_limits<double>::infinity());
  std::vector<int> via(G, root);
  std::vector<char> in(G, 0);
  in[root] = 1;
  for (int g = 0; g < G; ++g) {
    if (!in[g]) best[g] = weight(root, g), via[g] = root;
  }
  for (int step = 1; step < G; ++step) {
    int next = -1;
    for (int g = 0; g < G; ++g) {
      if (!in[g] && (next < 0 || best[g] < best[next])) next = g;
    }
    FBM_CHECK(next >= 0);  // step < G: some group is still outside the tree
    in[next] = 1;
    parent[next] = via[next];
    for (int g = 0; g < G; ++g) {
      if (!in[g] && weight(next, g) < best[g]) best[g] = weight(next, g), via[g] = next;
    }
  }
  return parent;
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

// The mean of the known d(x, y), x in a, y in b, x != y; NaN when none is known.
double MeanBetween(const Eigen::MatrixXd& d, const std::vector<int>& a, const std::vector<int>& b) {
  double sum = 0;
  int n = 0;
  for (int x : a) {
    for (int y : b) {
      if (x != y && !std::isnan(d(x, y))) sum += d(x, y), ++n;
    }
  }
  return n > 0 ? sum / n : NAN;
}

// Frames of the joint residuals: 500 spread over the capture (a residual is an RMS over them).
constexpr int kJointResidualFrames = 500;

// The poses, joint residuals and answers of `weighable` of RelinkByJointResidual, by the groups'
// markers: functions of the markers alone, kept for a later call on groups of which only some
// changed (the tree rebuilt after step 6 moved a few markers).
struct JointEvidenceCache {
  using Markers = std::vector<int>;
  std::map<Markers, ClusterPoses> poses;
  std::map<std::pair<Markers, Markers>, double> residual;  // (posed, other)
  std::map<std::pair<Markers, Markers>, char> weighable;   // (lower index, higher index)
};

// Step 5b: each link checked by its joint (see AutoOptions::joint_relink). The joint residual of
// every pair of groups of which one has three or more markers (in parallel; each pair on its
// own, so the result does not depend on the threads), then, in breadth-first order from the root
// of the tree as built, each group takes the candidate outside its own subtree with the smallest
// residual when that is below its parent's. A link without a residual (both groups under three
// markers) is kept, and so is one that weighable(g, h) (asked with g < h, from several threads at
// once) says cannot be weighed. What `cache` holds is not computed again. Returns the number of
// links changed.
int RelinkByJointResidual(const Trajectories& t, const std::vector<std::vector<int>>& groups, int root,
                          int reference_frame, int num_threads, const std::function<bool(int, int)>& weighable,
                          JointEvidenceCache* cache, std::vector<int>* parent) {
  const int G = static_cast<int>(groups.size());
  const auto threads = static_cast<unsigned>(std::max(0, num_threads));
  // Each group's poses once (a group of three or more markers is posed in its pairs; of two such
  // groups the first), then every pair: those not in the cache, on all threads.
  std::vector<int> to_pose;
  for (int g = 0; g < G; ++g) {
    if (groups[g].size() >= 3 && !cache->poses.count(groups[g])) to_pose.push_back(g);
  }
  std::vector<ClusterPoses> new_poses(to_pose.size());
  internal::ParallelFor(to_pose.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) new_poses[i] = ComputeClusterPoses(t, groups[to_pose[i]], reference_frame, kJointResidualFrames);
  }, 1, threads);
  for (std::size_t i = 0; i < to_pose.size(); ++i) cache->poses.emplace(groups[to_pose[i]], std::move(new_poses[i]));
  std::vector<std::pair<int, int>> pairs, to_fit;  // (posed, other)
  for (int g = 0; g < G; ++g) {
    for (int h = g + 1; h < G; ++h) {
      if (groups[g].size() < 3 && groups[h].size() < 3) continue;
      const auto pair = groups[g].size() >= 3 ? std::pair{g, h} : std::pair{h, g};
      pairs.push_back(pair);
      if (!cache->residual.count({groups[pair.first], groups[pair.second]})) to_fit.push_back(pair);
    }
  }
  std::vector<double> residual(to_fit.size(), NAN);
  internal::ParallelFor(to_fit.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      const auto [posed, other] = to_fit[i];
      residual[i] = ComputeJointResidual(t, cache->poses.at(groups[posed]), groups[other]);
    }
  }, 1, threads);
  for (std::size_t i = 0; i < to_fit.size(); ++i) cache->residual.emplace(std::pair{groups[to_fit[i].first], groups[to_fit[i].second]}, residual[i]);
  Eigen::MatrixXd j = Eigen::MatrixXd::Constant(G, G, NAN);
  for (const auto& [g, h] : pairs) j(g, h) = j(h, g) = cache->residual.at({groups[g], groups[h]});
  std::vector<int> order = {root};
  for (std::size_t k = 0; k < order.size(); ++k) {
    for (int g = 0; g < G; ++g) {
      if ((*parent)[g] == order[k] && g != root) order.push_back(g);
    }
  }
  // h is in g's subtree when g is on its way to the root.
  auto in_subtree = [&](int h, int g) {
    for (int x = h, steps = 0; x >= 0 && steps <= G; x = (*parent)[x], ++steps) {
      if (x == g) return true;
    }
    return false;
  };
  // Whether each link the loop below may weigh can be weighed, in parallel, for the pair (g, h)
  // as weighable(min, max): g's link to its parent and to every group with a smaller residual (a
  // group's parent changes only at its own turn, so these are all the loop can ask about).
  Eigen::Matrix<char, Eigen::Dynamic, Eigen::Dynamic> can_weigh = Eigen::Matrix<char, Eigen::Dynamic, Eigen::Dynamic>::Zero(G, G);
  std::vector<std::pair<int, int>> asked;
  auto ask = [&](int g, int h) {
    if (can_weigh(g, h)) return;
    can_weigh(g, h) = can_weigh(h, g) = 1;
    asked.emplace_back(std::min(g, h), std::max(g, h));
  };
  for (int g = 0; g < G; ++g) {
    const int p = (*parent)[g];
    if (p < 0 || std::isnan(j(g, p))) continue;
    ask(g, p);
    for (int h = 0; h < G; ++h) {
      if (h != g && j(g, h) < j(g, p)) ask(g, h);  // NaN: never
    }
  }
  std::vector<std::pair<int, int>> to_ask;
  for (const auto& [g, h] : asked) {
    if (!cache->weighable.count({groups[g], groups[h]})) to_ask.emplace_back(g, h);
  }
  std::vector<char> answers(to_ask.size(), 0);
  internal::ParallelFor(to_ask.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) answers[i] = weighable(to_ask[i].first, to_ask[i].second);
  }, 1, threads);
  for (std::size_t i = 0; i < to_ask.size(); ++i) cache->weighable.emplace(std::pair{groups[to_ask[i].first], groups[to_ask[i].second]}, answers[i]);
  for (const auto& [g, h] : asked) can_weigh(g, h) = can_weigh(h, g) = cache->weighable.at({groups[g], groups[h]});
  int changes = 0;
  for (int g : order) {
    const int p = (*parent)[g];
    if (p < 0 || std::isnan(j(g, p)) || !can_weigh(g, p)) continue;
    int best = p;
    for (int h = 0; h < G; ++h) {
      if (h != g && !std::isnan(j(g, h)) && j(g, h) < j(g, best) && !in_subtree(h, g) && can_weigh(g, h)) best = h;
    }
    if (best != p) (*parent)[g] = best, ++changes;
  }
  return changes;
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

Eigen::MatrixXd NearestMeanWeights(const std::vector<std::vector<int>>& groups, const Eigen::MatrixXd& range) {
  const int G = static_cast<int>(groups.size());
  // n(g, h): the mean over g's markers of their smallest known range to h; NaN when none.
  Eigen::MatrixXd n = Eigen::MatrixXd::Constant(G, G, NAN);
  for (int g = 0; g < G; ++g) {
    for (int h = 0; h < G; ++h) {
      if (g == h) continue;
      double sum = 0;
      int count = 0;
      for (int a : groups[g]) {
        double nearest = INFINITY;
        for (int b : groups[h]) {
          if (!std::isnan(range(a, b))) nearest = std::min(nearest, range(a, b));
        }
        if (std::isfinite(nearest)) sum += nearest, ++count;
      }
      if (count > 0) n(g, h) = sum / count;
    }
  }
  Eigen::MatrixXd w = Eigen::MatrixXd::Constant(G, G, std::numeric_limits<double>::infinity());
  for (int g = 0; g < G; ++g) {
    for (int h = 0; h < G; ++h) {
      // Both directions are known or neither (a known range links a marker of each group).
      if (g != h && !std::isnan(n(g, h))) w(g, h) = 0.5 * (n(g, h) + n(h, g));
    }
  }
  return w;
}

std::string_view ParentRuleName(ParentRule rule) {
  switch (rule) {
    case ParentRule::kSpanningTree: return "spanning_tree";
    case ParentRule::kVotes: return "votes";
    case ParentRule::kNearestTree: return "nearest_tree";
  }
  return "?";
}

std::string_view AxisMarkerRuleName(AxisMarkerRule rule) {
  switch (rule) {
    case AxisMarkerRule::kOff: return "off";
    case AxisMarkerRule::kAccepted: return "accepted";
    case AxisMarkerRule::kRigid: return "rigid";
    case AxisMarkerRule::kBetter: return "better";
    case AxisMarkerRule::kEvery: return "every";
    case AxisMarkerRule::kRigidEvery: return "rigid-every";
    case AxisMarkerRule::kBridge: return "bridge";
  }
  return "?";
}

bool AutoOptions::IsValid(std::string* error) const {
  if (!noise.IsValid(error) || !gmm.IsValid(error)) return false;
  if (!(noise_floor_factor >= 0) || !std::isfinite(noise_floor_factor)) {
    *error = "auto: noise_floor_factor must be finite and >= 0";
    return false;
  }
  if (!(min_rotation_deg >= 0) || !std::isfinite(min_rotation_deg)) {
    *error = "auto: min_rotation_deg must be finite and >= 0";
    return false;
  }
  if (!(vote_distance_weight >= 0) || !std::isfinite(vote_distance_weight)) {
    *error = "auto: vote_distance_weight must be finite and >= 0";
    return false;
  }
  if (!(slide_min_noise >= 0) || !std::isfinite(slide_min_noise)) {
    *error = "auto: slide_min_noise must be finite and >= 0";
    return false;
  }
  if (!(deformation_allowance >= 0 && deformation_allowance < 1)) {
    *error = "auto: deformation_allowance must be in [0, 1)";
    return false;
  }
  if (!(max_share_above >= 0 && max_share_above <= 1)) {
    *error = "auto: max_share_above must be in [0, 1]";
    return false;
  }
  if (!(computed_max_range_mm >= 0) || !std::isfinite(computed_max_range_mm)) {
    *error = "auto: computed_max_range_mm must be finite and >= 0";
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
          {"gmm", gmm.SelectorName()},
          {"gmm_transform", gmm.TransformName()},
          {"gmm_kmax", gmm.kmax},
          {"gmm_em", gmm.em.acceleration == EmAcceleration::kSquarem ? "squarem" : "plain"},
          {"gmm_em_bins_above", gmm.em.max_support_points},
          {"use_coherence", use_coherence},
          {"noise_floor_factor", noise_floor_factor},
          {"deformation_allowance", deformation_allowance},
          {"local_scale", local_scale},
          {"vote_distance_weight", vote_distance_weight},
          {"rigid_cores", rigid_cores},
          {"min_rotation_deg", min_rotation_deg},
          {"clustering", clustering == AutoClustering::kLinkage ? "linkage" : "scan"},
          {"linkage", LinkageName(linkage)},
          {"log_linkage", log_linkage},
          {"max_share_above", max_share_above},
          {"rejoin_pieces", rejoin_pieces},
          {"slide_min_noise", slide_min_noise},
          {"refine", refine},
          {"parents", std::string(ParentRuleName(parents))},
          {"joint_relink", joint_relink},
          {"relink_turning_only", relink_turning_only},
          {"axis_markers", std::string(AxisMarkerRuleName(axis_markers))},
          {"min_valid_fraction", min_valid_fraction},
          {"computed_max_range_mm", computed_max_range_mm}};
}

void InferAutoStructure(const AutoOptions& options, const PairwiseRangeOptions& range_options, const Trajectories& t,
                        const PairwiseRanges& ranges, const TdcbResult& tdcb, FbmModel* model,
                        const RangeMixture* distance_mixture) {
  std::string error;
  if (!options.IsValid(&error)) throw Error(error);
  const int M = t.NumMarkers();
  const Eigen::MatrixXd& RC = ranges.coherence_range;

  // 0. Computed points: pairs whose distance stays within computed_max_range_mm.
  const std::vector<int> follows = FindComputedPoints(options, ranges.distance_range);
  model->computed.clear();
  for (int m = 0; m < M; ++m) {
    if (follows[m] >= 0) model->computed.push_back(m);
  }
  Eigen::MatrixXd without_computed;
  if (!model->computed.empty()) {
    without_computed = ranges.distance_range;
    for (int m : model->computed) without_computed.row(m).setConstant(NAN), without_computed.col(m).setConstant(NAN);
    distance_mixture = nullptr;  // fitted with the computed points: refit without them
  }
  const Eigen::MatrixXd& RE = model->computed.empty() ? ranges.distance_range : without_computed;

  // 1. Noise and the noise floor of each pair's R^E. The percentile levels are those of R^E;
  //    the pipeline's defaults are the paper's 0.5 and 99.5.
  MarkerNoiseOptions noise_options = options.noise;
  noise_options.num_threads = range_options.num_threads;
  const MarkerNoise noise = EstimateMarkerNoise(noise_options, t);
  model->marker_noise_mm = noise.sigma_mm;
  const double range_factor =
      NormalRangeFactor(range_options.distance_low_percent, range_options.distance_high_percent);
  auto sigma = [&](int m) { return std::isfinite(noise.sigma_mm[m]) ? noise.sigma_mm[m] : noise.median_sigma_mm; };

  // 2. Thresholds.
  {
    const RangeMixture own = distance_mixture ? RangeMixture{} : FitRangeMixture("distance", options.gmm, RE);
    model->distance_threshold = RangeThreshold(distance_mixture ? *distance_mixture : own, 1.0);
  }
  if (options.use_coherence) model->coherence_threshold = ComputeRangeThreshold("coherence", options.gmm, RC, 1.0);
  const double te = model->distance_threshold.value, tc = model->coherence_threshold.value;

  // The deformation allowance, from the median R^E.
  double allowance = 0;
  {
    std::vector<double> known;
    for (int a = 0; a < M; ++a) {
      for (int b = a + 1; b < M; ++b) {
        if (!std::isnan(RE(a, b))) known.push_back(RE(a, b));
      }
    }
    if (!known.empty()) {
      std::nth_element(known.begin(), known.begin() + static_cast<long>(known.size() / 2), known.end());
      allowance = options.deformation_allowance * known[known.size() / 2];
    }
  }
  // 3. Dissimilarities (with and without the allowance) and clustering.
  // Each marker's local scale: its smallest R^E to any marker (0 without a known pair, and for
  // a fragment seen in fewer than min_valid_fraction of the frames: its nearest partner is
  // within its own scale by definition, and a fragment claims no body part).
  std::vector<double> scale(M, 0.0);
  if (options.local_scale) {
    for (int a = 0; a < M; ++a) {
      if (t.NumValid(a) < options.min_valid_fraction * t.NumFrames()) continue;
      double best = INFINITY;
      for (int b = 0; b < M; ++b) {
        if (b != a && !std::isnan(RE(a, b))) best = std::min(best, RE(a, b));
      }
      scale[a] = std::isfinite(best) ? best : 0.0;
    }
  }
  Eigen::MatrixXd z = Eigen::MatrixXd::Constant(M, M, NAN), z_rigid = z;
  int floor_wins = 0, scale_wins = 0;
  auto dissimilarity = [&](double ratio) { return options.log_linkage ? std::log(std::max(ratio, 1e-12)) : ratio; };
  for (int a = 0; a < M; ++a) {
    for (int b = a + 1; b < M; ++b) {
      if (std::isnan(RE(a, b))) continue;
      const double floor = options.noise_floor_factor * range_factor * std::hypot(sigma(a), sigma(b));
      double rigid_limit = std::isfinite(te) ? te : 0.0;
      if (std::isfinite(floor) && floor > rigid_limit) rigid_limit = floor, ++floor_wins;
      double limit = std::max(rigid_limit, allowance);
      if (scale[a] + scale[b] > limit) limit = scale[a] + scale[b], ++scale_wins;
      double ratio = RE(a, b) / std::max(limit, 1e-9), rigid_ratio = RE(a, b) / std::max(rigid_limit, 1e-9);
      if (options.use_coherence && std::isfinite(tc) && !std::isnan(RC(a, b))) {
        ratio = std::max(ratio, RC(a, b) / std::max(tc, 1e-12));
        rigid_ratio = std::max(rigid_ratio, RC(a, b) / std::max(tc, 1e-12));
      }
      z(a, b) = z(b, a) = dissimilarity(ratio);
      z_rigid(a, b) = z_rigid(b, a) = dissimilarity(rigid_ratio);
    }
  }
  const double cut = options.log_linkage ? 0.0 : 1.0;
  std::vector<std::vector<int>> clusters;
  int moves = 0;
  std::vector<double> merge_heights;
  std::vector<int> core(M, -1);
  int num_cores = 0, cores_unified = 0, pieces_rejoined = 0, slid = 0;
  // Whether clusters a and b (one of three or more markers) are close on average (mean
  // dissimilarity <= cut) and turn against each other by no more than max(min_rotation_deg,
  // 3 noise sd) and, `with_allowance`, the rotation the allowance lets clusters of their
  // size make: allowance / mean(r_a, r_b) rad, r the RMS radii.
  // The rotation of clusters a and b against each other (noise: the larger sigma of their
  // markers), and the rotation below which they do not turn: max(min_rotation_deg, 3 noise sd).
  // With `posed`, the poses of the cluster the test fits (a when it has three or more markers).
  auto relative_rotation = [&](const std::vector<int>& a, const std::vector<int>& b, const ClusterPoses* posed = nullptr) {
    double sigma_ab = 0;
    for (int m : a) sigma_ab = std::max(sigma_ab, sigma(m));
    for (int m : b) sigma_ab = std::max(sigma_ab, sigma(m));
    return posed ? ComputeRelativeRotation(t, *posed, a, b, sigma_ab, tdcb.static_frame)
                 : ComputeRelativeRotation(t, a, b, sigma_ab, tdcb.static_frame);
  };
  auto still_bound_deg = [&](const RelativeRotation& rot) { return std::max(options.min_rotation_deg, 3.0 * rot.noise_sd_deg); };
  auto turn_together = [&](const std::vector<int>& a, const std::vector<int>& b, bool with_allowance) {
    if (!(MeanBetween(z, a, b) <= cut)) return false;
    const RelativeRotation rot = relative_rotation(a, b);
    if (!rot.ok) return false;
    double bound = still_bound_deg(rot);
    if (with_allowance) bound = std::max(bound, 2.0 * allowance / (rot.radius_a_mm + rot.radius_b_mm) * 180.0 / M_PI);
    return rot.p99_deg <= bound;
  };
  // Pieces of one body part that the linkage left apart: large clusters (three or more
  // markers) that turn together within the allowance are joined; then a piece of one or two
  // markers joins the large cluster it is closest to on average when each of its markers moves in
  // that cluster's frame by no more than the allowance.
  auto RejoinPieces = [&](std::vector<std::vector<int>>* cs) {
    const int C = static_cast<int>(cs->size());
    DisjointSets sets(C);
    int joined = 0;
    // The rigid core a cluster holds (-1: none); two different cores are separate rigid bodies
    // (the strict rotation test has already joined those that do not turn), never joined here.
    auto core_of = [&](const std::vector<int>& c) {
      for (int m : c) {
        if (!core.empty() && core[m] >= 0) return core[m];
      }
      return -1;
    };
    std::vector<int> cluster_core(C);
    for (int i = 0; i < C; ++i) cluster_core[i] = core_of((*cs)[i]);
    auto cores_differ = [&](int i, int j) {
      const int a = cluster_core[sets.Find(i)], b = cluster_core[sets.Find(j)];
      return a >= 0 && b >= 0 && a != b;
    };
    auto join = [&](int keep, int other) {
      const int c = cluster_core[sets.Find(keep)] >= 0 ? cluster_core[sets.Find(keep)] : cluster_core[sets.Find(other)];
      sets.Join(keep, other);
      cluster_core[sets.Find(keep)] = c;
      ++joined;
    };
    for (int i = 0; i < C; ++i) {
      for (int j = i + 1; j < C; ++j) {
        const auto& a = (*cs)[i];
        const auto& b = (*cs)[j];
        if (std::min(a.size(), b.size()) < 3 || sets.Find(i) == sets.Find(j) || cores_differ(i, j)) continue;
        if (turn_together(a, b, true)) join(i, j);
      }
    }
    std::vector<std::vector<int>> large(C);
    for (int i = 0; i < C; ++i) {
      if ((*cs)[i].size() >= 3) large[sets.Find(i)].insert(large[sets.Find(i)].end(), (*cs)[i].begin(), (*cs)[i].end());
    }
    // Each large cluster's poses, fitted once for all the pieces tried against it (the same
    // displacements, spreads and rotations as fitted for each), on first use (the slide tests
    // below fit theirs before they run side by side).
    std::vector<std::optional<ClusterPoses>> large_poses(C);
    auto poses_of = [&](int r) -> const ClusterPoses& {
      if (!large_poses[r]) large_poses[r] = ComputeClusterPoses(t, large[r], tdcb.static_frame, kMotionFrames, range_options.num_threads);
      return *large_poses[r];
    };
    // Whether piece a (two markers) slides in the frame of large cluster r without turning.
    auto slides = [&](const std::vector<int>& a, int r) {
      const std::vector<int>& c = large[r];
      double moved = 0, sigma_ac = 0;
      for (int x : a) {
        const double d = ComputeRelativeSpread(t, poses_of(r), c, x, tdcb.static_frame);
        if (!(d <= allowance)) return false;  // NaN: no
        moved = std::max(moved, d);
      }
      for (int m : a) sigma_ac = std::max(sigma_ac, sigma(m));
      for (int m : c) sigma_ac = std::max(sigma_ac, sigma(m));
      if (!(moved > options.slide_min_noise * sigma_ac)) return false;
      const RelativeRotation rot = relative_rotation(c, a, &poses_of(r));
      return rot.ok && rot.p99_deg <= still_bound_deg(rot);
    };
    // The large clusters a two-marker piece may slide in, nearest on average first, and the first
    // of them it slides in (-1: none; each test fits a pose per frame).
    using Nearest = std::vector<std::pair<double, int>>;
    auto nearest_of = [&](int i) {
      Nearest nearest;
      for (int r = 0; r < C; ++r) {
        if (large[r].empty() || sets.Find(r) == sets.Find(i)) continue;
        const double mean = MeanBetween(z, (*cs)[i], large[r]);
        if (!std::isnan(mean)) nearest.emplace_back(mean, r);
      }
      std::sort(nearest.begin(), nearest.end());
      return nearest;
    };
    // The tests are tried as many at a time as there are threads, the first that passes in the
    // list's order taken: the same result as one at a time (at most threads - 1 tests more).
    const int threads = range_options.num_threads > 0 ? range_options.num_threads : internal::HardwareThreads();
    auto first_slide = [&](int i, const Nearest& nearest) {
      const auto step = static_cast<std::size_t>(threads);
      std::vector<char> passes(step);
      for (std::size_t from = 0; from < nearest.size(); from += step) {
        const std::size_t n = std::min(step, nearest.size() - from);
        // Every test needs its cluster's poses: those not fitted yet, side by side (one thread each).
        std::vector<int> unposed;
        for (std::size_t k = 0; k < n; ++k) {
          if (!large_poses[nearest[from + k].second]) unposed.push_back(nearest[from + k].second);
        }
        const int pose_threads = unposed.size() > 1 ? 1 : range_options.num_threads;
        internal::ParallelForEachJob(unposed.size(), [&](std::size_t u) {
          large_poses[unposed[u]] = ComputeClusterPoses(t, large[unposed[u]], tdcb.static_frame, kMotionFrames, pose_threads);
        }, static_cast<unsigned>(threads));
        internal::ParallelForEachJob(n, [&](std::size_t k) { passes[k] = slides((*cs)[i], nearest[from + k].second); },
                                     static_cast<unsigned>(threads));
        for (std::size_t k = 0; k < n; ++k) {
          if (passes[k]) return nearest[from + k].second;
        }
      }
      return -1;
    };
    for (int i = 0; i < C; ++i) {
      const auto& a = (*cs)[i];
      if (a.size() >= 3) continue;
      int best = -1;
      double best_mean = cut;
      for (int r = 0; r < C; ++r) {
        const double mean = large[r].empty() || cores_differ(r, i) ? NAN : MeanBetween(z, a, large[r]);
        if (!(mean <= best_mean)) continue;
        bool rides = true;
        for (int x : a) rides = rides && ComputeRelativeDisplacement(t, poses_of(r), large[r], x, tdcb.static_frame) <= allowance;  // NaN: no
        if (rides) best = r, best_mean = mean;
      }
      if (best < 0 && a.size() == 2 && options.slide_min_noise > 0) {  // a sliding piece, whatever its ratios
        // The nearest large cluster it slides in: tried from the nearest on average, the first
        // that passes.
        best = first_slide(i, nearest_of(i));
        if (best >= 0) ++slid;
      }
      if (best >= 0) join(best, i);
    }
    std::vector<std::vector<int>> out(C);
    for (int i = 0; i < C; ++i) {
      const int r = sets.Find(i);
      out[r].insert(out[r].end(), (*cs)[i].begin(), (*cs)[i].end());
    }
    cs->clear();
    for (auto& c : out) {
      if (c.empty()) continue;
      std::sort(c.begin(), c.end());
      cs->push_back(std::move(c));
    }
    return joined;
  };
  if (options.clustering == AutoClustering::kLinkage) {
    LinkageOptions lo;
    lo.linkage = options.linkage;
    lo.threshold = cut;
    lo.max_share_above = options.max_share_above;
    if (options.rigid_cores) {
      for (const auto& c : ComputeLinkageClusters(lo, z_rigid).clusters) {
        if (c.size() < 2) continue;
        for (int m : c) core[m] = num_cores;
        ++num_cores;
      }
    } else {
      core.clear();
    }
    // Cores that do not turn against each other are one body part: unify their labels.
    int unified = 0;
    if (options.rigid_cores && options.min_rotation_deg > 0 && num_cores > 1) {
      std::vector<std::vector<int>> members(num_cores);
      for (int m = 0; m < M; ++m) {
        if (core[m] >= 0) members[core[m]].push_back(m);
      }
      // Each test compares two cores' own markers, whatever was joined before it: all of them
      // first, on all threads, then the joins in the order of the pairs.
      std::vector<std::pair<int, int>> pairs;
      for (int i = 0; i < num_cores; ++i) {
        for (int j = i + 1; j < num_cores; ++j) pairs.emplace_back(i, j);
      }
      std::vector<char> turns(pairs.size(), 0);
      internal::ParallelForEachJob(pairs.size(), [&](std::size_t k) {
        turns[k] = turn_together(members[pairs[k].first], members[pairs[k].second], false);
      }, static_cast<unsigned>(std::max(0, range_options.num_threads)));
      DisjointSets sets(num_cores);
      for (std::size_t k = 0; k < pairs.size(); ++k) {
        const auto [i, j] = pairs[k];
        if (sets.Find(i) != sets.Find(j) && turns[k]) sets.Join(i, j), ++unified;
      }
      for (int m = 0; m < M; ++m) {
        if (core[m] >= 0) core[m] = sets.Find(core[m]);
      }
    }
    cores_unified = unified;
    LinkageClusters lc = ComputeLinkageClusters(lo, z, core);
    clusters = std::move(lc.clusters);
    merge_heights = std::move(lc.merge_heights);
    if (options.rejoin_pieces) pieces_rejoined = RejoinPieces(&clusters);
  } else {
    // The paper's scan on the ratios (a ratio <= 1 on both criteria is the paper's "both below").
    Eigen::MatrixXd ratio = options.log_linkage ? Eigen::MatrixXd(z.array().exp()) : z;
    clusters = ComputeSiblingClusters(tdcb.order, ratio, ratio, 1.0, 1.0);
  }
  if (options.clustering == AutoClustering::kScan) core.clear();
  if (options.refine) moves = RefineClusters(z, cut, 20, &clusters, core);

  // 4. Unassigned markers.
  std::vector<std::vector<int>> groups;
  model->unassigned.clear();
  for (auto& c : clusters) {
    if (c.size() == 1 && std::binary_search(model->computed.begin(), model->computed.end(), c[0])) continue;
    if (c.size() == 1) {
      const int m = c[0];
      bool any_known = false;
      for (int b = 0; b < M && !any_known; ++b) any_known = b != m && !std::isnan(RE(m, b));
      const double valid = static_cast<double>(t.NumValid(m)) / std::max(1, t.NumFrames());
      if (!any_known || valid < options.min_valid_fraction) {
        model->unassigned.push_back(m);
        continue;
      }
    }
    groups.push_back(c);
  }
  std::sort(model->unassigned.begin(), model->unassigned.end());
  if (groups.empty()) {  // nothing but fragments: keep them all as one claimless group each
    for (int m : model->unassigned) groups.push_back({m});
    model->unassigned.clear();
  }

  // The votes' R^E with the spatial tie-break: plus vote_distance_weight times the rigid
  // threshold (the R^E a rigid pair shows; the median marker's noise floor when there is none)
  // per median inter-marker distance in the most static frame (pairs without a position there:
  // R^E alone). Both scales are the capture's, not a pair's: the tie-break does not depend on
  // the orientation (the per-marker noise estimates do, slightly).
  Eigen::MatrixXd vote_range;
  if (options.vote_distance_weight > 0) {
    vote_range = RE;
    const int f = tdcb.static_frame;
    Eigen::MatrixXd d = Eigen::MatrixXd::Constant(M, M, NAN);
    std::vector<double> all;
    for (int a = 0; a < M; ++a) {
      for (int b = a + 1; b < M; ++b) {
        if (f < 0 || !t.IsValid(a, f) || !t.IsValid(b, f)) continue;
        d(a, b) = d(b, a) = (t.Position(a, f) - t.Position(b, f)).norm();
        all.push_back(d(a, b));
      }
    }
    if (!all.empty()) {
      std::nth_element(all.begin(), all.begin() + static_cast<long>(all.size() / 2), all.end());
      const double median = std::max(all[all.size() / 2], 1e-9);
      const double unit = std::isfinite(te) && te > 0 ? te : range_factor * std::sqrt(2.0) * noise.median_sigma_mm;
      for (int a = 0; a < M; ++a) {
        for (int b = 0; b < M; ++b) {
          if (a == b || std::isnan(RE(a, b)) || std::isnan(d(a, b))) continue;
          vote_range(a, b) = RE(a, b) + options.vote_distance_weight * unit * d(a, b) / median;
        }
      }
    }
  }

  // Ids and member order by TDCB, the root, and the parents (votes, or a spanning tree).
  std::vector<int> rank(M, 0);
  for (int k = 0; k < static_cast<int>(tdcb.order.size()); ++k) rank[tdcb.order[k]] = k;
  int root = 0;
  ParentVotesResult votes;
  std::vector<int> parent;
  int joint_relinks = 0;
  JointEvidenceCache joint_evidence;  // across the builds of the tree
  auto build_tree = [&] {
    for (auto& g : groups) std::sort(g.begin(), g.end(), [&](int a, int b) { return rank[a] < rank[b]; });
    std::sort(groups.begin(), groups.end(), [&](const auto& a, const auto& b) { return rank[a[0]] < rank[b[0]]; });
    const int G = static_cast<int>(groups.size());
    root = 0;
    int best_rank = std::numeric_limits<int>::max();
    for (int g = 0; g < G; ++g) {
      for (int m : groups[g]) {
        if (m == tdcb.peak_marker) best_rank = -1, root = g;
        if (best_rank >= 0 && rank[m] < best_rank) best_rank = rank[m], root = g;
      }
      if (best_rank < 0) break;
    }
    const Eigen::MatrixXd& parent_range = options.vote_distance_weight > 0 ? vote_range : RE;
    votes = ComputeParentVotes(groups, parent_range, root);
    parent = votes.parent;
    if (options.parents == ParentRule::kNearestTree && G > 1) parent = SpanningTreeParents(NearestMeanWeights(groups, parent_range), root);
    if (options.parents == ParentRule::kSpanningTree && G > 1) {
      Eigen::MatrixXd w = Eigen::MatrixXd::Constant(G, G, std::numeric_limits<double>::infinity());
      for (int g = 0; g < G; ++g) {
        for (int h = g + 1; h < G; ++h) {
          for (int a : groups[g]) {
            for (int b : groups[h]) {
              if (!std::isnan(RE(a, b))) w(g, h) = w(h, g) = std::min(w(g, h), RE(a, b));
            }
          }
        }
      }
      parent = SpanningTreeParents(w, root);
    }
    // Whether the residual of groups g and h can weigh a link: they turn against each other
    // (or their rotation cannot be measured), when relink_turning_only. Called from several
    // threads at once: nothing shared is written.
    auto weighable = [&](int g, int h) {
      if (!options.relink_turning_only) return true;
      const RelativeRotation rot = relative_rotation(groups[g], groups[h]);
      return !rot.ok || rot.p99_deg > still_bound_deg(rot);
    };
    joint_relinks = options.joint_relink && G > 1
                        ? RelinkByJointResidual(t, groups, root, tdcb.static_frame, range_options.num_threads, weighable,
                                                &joint_evidence, &parent)
                        : 0;
  };
  build_tree();

  // 6. Markers on a joint's axis go to the proximal part (the parent).
  int axis_moves = 0;
  if (options.axis_markers != AxisMarkerRule::kOff) {
    const bool rigid = options.axis_markers == AxisMarkerRule::kRigid || options.axis_markers == AxisMarkerRule::kRigidEvery;
    const Eigen::MatrixXd& d = rigid ? z_rigid : z;
    std::vector<std::vector<int>> moved = groups;
    for (int g = 0; g < static_cast<int>(groups.size()); ++g) {
      const int p = parent[g];
      if (p < 0 || groups[g].size() < 2) continue;
      for (int m : groups[g]) {
        // The mean known dissimilarity of m to the other members of a group; NaN: none known.
        auto mean_to = [&](const std::vector<int>& members) { return MeanBetween(d, {m}, members); };
        double to_parent = mean_to(groups[p]);
        const bool bridge = options.axis_markers == AxisMarkerRule::kBridge;
        if (options.axis_markers == AxisMarkerRule::kEvery || options.axis_markers == AxisMarkerRule::kRigidEvery || bridge) {
          // the largest, as complete linkage judges
          for (int b : groups[p]) {
            if (!std::isnan(d(m, b))) to_parent = std::max(to_parent, d(m, b));
          }
        }
        bool better = options.axis_markers != AxisMarkerRule::kBetter || to_parent <= mean_to(groups[g]);
        if (bridge) {  // m's farthest R^E to the parent below every other member's nearest
          double farthest = -1, others_nearest = std::numeric_limits<double>::infinity();
          for (int b : groups[p]) {
            if (!std::isnan(RE(m, b))) farthest = std::max(farthest, RE(m, b));
            for (int y : groups[g]) {
              if (y != m && !std::isnan(RE(y, b))) others_nearest = std::min(others_nearest, RE(y, b));
            }
          }
          better = farthest >= 0 && farthest < others_nearest;
        }
        // The group keeps at least one marker.
        if (to_parent <= cut && better && moved[g].size() > 1) {
          moved[g].erase(std::find(moved[g].begin(), moved[g].end(), m));
          moved[p].push_back(m);
          ++axis_moves;
        }
      }
    }
    if (axis_moves > 0) {
      groups = std::move(moved);
      build_tree();
    }
  }
  const int G = static_cast<int>(groups.size());
  model->groups.clear();
  for (int g = 0; g < G; ++g) model->groups.push_back({g, groups[g], groups[g].front(), parent[g], votes.votes[g]});
  // Computed points ride with the point they keep their distance to, after the group's own
  // markers (they decide nothing: not the initial marker, not the parents).
  {
    std::vector<int> group_of(M, -1);
    for (int g = 0; g < G; ++g) {
      for (int m : groups[g]) group_of[m] = g;
    }
    for (int m : model->computed) {
      if (group_of[follows[m]] >= 0) {
        model->groups[group_of[follows[m]]].markers.push_back(m);
      } else {
        model->unassigned.push_back(m);
      }
    }
    std::sort(model->unassigned.begin(), model->unassigned.end());
  }
  model->root_group = root;
  model->notes.insert(model->notes.end(), votes.notes.begin(), votes.notes.end());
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
                      {"noise_range_factor", range_factor},
                      {"computed_points", model->computed.size()},
                      {"deformation_allowance_mm", allowance},
                      {"pairs_limited_by_noise_floor", floor_wins},
                      {"pairs_limited_by_local_scale", scale_wins},
                      {"local_scale_mm", scale},
                      {"merges", merge_heights.size()},
                      {"rigid_cores", num_cores},
                      {"cores_joined_without_rotation", cores_unified},
                      {"pieces_rejoined", pieces_rejoined},
                      {"pieces_joined_sliding", slid},
                      {"refinement_moves", moves},
                      {"axis_markers_to_parent", axis_moves},
                      {"joint_relinks", joint_relinks},
                      {"clusters", clusters.size()},
                      {"options", options.ToJson()}};
}

}  // namespace fbm
