#include "fbm/gmm/figueiredo_jain.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <random>

#include <Eigen/Cholesky>

#include "fbm/core/error.h"
#include "fbm/core/internal/vector_math.h"
#include "fbm/gmm/equal_count_bins.h"

namespace fbm {
namespace {

// The points the EM runs on: columns of `x` with counts, and (binned data) the covariance of
// the values each bin stands for about the bin's mean.
struct Support {
  Eigen::MatrixXd x;        // d x s
  Eigen::ArrayXd count;     // s
  Eigen::MatrixXd within;   // d*d x s, within-bin covariance, column-major (binned data; else 0)
  bool binned = false;
  double n = 0;             // sum of counts
  // 1-D data: the points and within-bin variances as contiguous arrays (rows of a column-major
  // matrix are strided, which keeps Eigen from vectorising the inner loops).
  Eigen::ArrayXd x1, within1;
};

// Splits the columns idx[lo, hi) of data into `leaves` equal-count cells by recursive median
// cuts along the widest dimension (a k-d tree); each leaf becomes one support point.
void SplitCells(const Eigen::MatrixXd& data, std::vector<Eigen::Index>& idx, std::size_t lo, std::size_t hi, int leaves,
                Support* s, Eigen::Index* used) {
  const Eigen::Index d = data.rows();
  if (leaves <= 1 || hi - lo < 2) {
    const double c = static_cast<double>(hi - lo);
    Eigen::VectorXd mean = Eigen::VectorXd::Zero(d);
    for (std::size_t i = lo; i < hi; ++i) mean += data.col(idx[i]);
    mean /= c;
    Eigen::MatrixXd w = Eigen::MatrixXd::Zero(d, d);
    for (std::size_t i = lo; i < hi; ++i) {
      const Eigen::VectorXd e = data.col(idx[i]) - mean;
      w += e * e.transpose();
    }
    s->x.col(*used) = mean;
    s->count[*used] = c;
    w /= c;
    s->within.col(*used) = Eigen::Map<const Eigen::VectorXd>(w.data(), d * d);
    ++*used;
    return;
  }
  Eigen::Index axis = 0;
  double widest = -1.0;
  for (Eigen::Index k = 0; k < d; ++k) {
    double mn = INFINITY, mx = -INFINITY;
    for (std::size_t i = lo; i < hi; ++i) {
      mn = std::min(mn, data(k, idx[i]));
      mx = std::max(mx, data(k, idx[i]));
    }
    if (mx - mn > widest) widest = mx - mn, axis = k;
  }
  const int left_leaves = leaves / 2;
  const std::size_t mid = lo + (hi - lo) * static_cast<std::size_t>(left_leaves) / static_cast<std::size_t>(leaves);
  std::nth_element(idx.begin() + static_cast<std::ptrdiff_t>(lo), idx.begin() + static_cast<std::ptrdiff_t>(mid),
                   idx.begin() + static_cast<std::ptrdiff_t>(hi),
                   [&](Eigen::Index a, Eigen::Index b) { return data(axis, a) < data(axis, b); });
  SplitCells(data, idx, lo, mid, left_leaves, s, used);
  SplitCells(data, idx, mid, hi, leaves - left_leaves, s, used);
}

Support MakeSupport(const Eigen::MatrixXd& data, int max_support);

Support MakeSupportWithRows(const Eigen::MatrixXd& data, int max_support) {
  Support s = MakeSupport(data, max_support);
  if (s.x.rows() == 1) {
    s.x1 = s.x.row(0).transpose().array();
    s.within1 = s.within.row(0).transpose().array();
  }
  return s;
}

Support MakeSupport(const Eigen::MatrixXd& data, int max_support) {
  Support s;
  const auto n = data.cols();
  const Eigen::Index d = data.rows();
  s.n = static_cast<double>(n);
  if (max_support <= 0 || n <= max_support) {
    s.x = data;
    s.count = Eigen::ArrayXd::Ones(n);
    s.within = Eigen::MatrixXd::Zero(d * d, n);
    return s;
  }
  s.binned = true;
  s.x.resize(d, max_support);
  s.count.resize(max_support);
  s.within.resize(d * d, max_support);
  Eigen::Index used = 0;
  if (d == 1) {  // equal-count bins of the sorted values
    std::vector<double> v(data.data(), data.data() + n);
    std::sort(v.begin(), v.end());
    const ValueBins bins = EqualCountBins(v, max_support);
    for (std::size_t b = 0; b < bins.mean.size(); ++b) {
      s.x(0, used) = bins.mean[b];
      s.count[used] = bins.count[b];
      s.within(0, used) = bins.within[b];
      ++used;
    }
  } else {
    std::vector<Eigen::Index> idx(static_cast<std::size_t>(n));
    std::iota(idx.begin(), idx.end(), 0);
    SplitCells(data, idx, 0, idx.size(), max_support, &s, &used);
  }
  s.x.conservativeResize(d, used);
  s.count.conservativeResize(used);
  s.within.conservativeResize(d * d, used);
  return s;
}

// log N(x_i; mean, cov) for every support point; for a bin, the mean of log N over the values
// it stands for (exact for one Gaussian: log N(bin mean) - tr(cov^-1 W) / 2, W the within-bin
// covariance).
void LogDensity(const Support& sup, const Eigen::VectorXd& mean, const Eigen::MatrixXd& cov, Eigen::Ref<Eigen::ArrayXd> out) {
  const Eigen::MatrixXd& x = sup.x;
  const Eigen::Index d = x.rows();
  if (d == 1) {  // the common case, vectorised directly and without temporaries
    const double v = cov(0, 0);
    out = ((sup.x1 - mean[0]).square() + sup.within1) * (-0.5 / v) - 0.5 * std::log(2 * std::numbers::pi * v);
    return;
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(cov);
  const Eigen::MatrixXd z = llt.matrixL().solve(x.colwise() - mean);
  const double log_det = 2.0 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
  out = -0.5 * z.colwise().squaredNorm().array().transpose() - 0.5 * log_det -
        0.5 * static_cast<double>(d) * std::log(2 * std::numbers::pi);
  if (sup.binned) {
    const Eigen::MatrixXd inv = llt.solve(Eigen::MatrixXd::Identity(d, d));
    out -= 0.5 * (Eigen::Map<const Eigen::RowVectorXd>(inv.data(), d * d) * sup.within).array().transpose();
  }
}

struct State {
  std::vector<double> alpha;  // unnormalised weights; 0 = annihilated
  std::vector<Eigen::VectorXd> mean;
  std::vector<Eigen::MatrixXd> cov;
  Eigen::ArrayXXd logp;  // s x k: log N(x_i; theta_m)
};

}  // namespace

bool FigueiredoJainOptions::IsValid(std::string* error) const {
  if (kmin < 1 || kmax < kmin || kmax > 100) {
    *error = "Figueiredo-Jain needs 1 <= kmin <= kmax <= 100";
    return false;
  }
  if (!(min_support >= 0) || !(tolerance > 0) || max_sweeps_per_level < 1 || !(min_sd_fraction >= 0) || !(min_sd_absolute > 0) ||
      max_support_points < 0) {
    *error = "Figueiredo-Jain: invalid tolerance, sweeps, variance floor or support size";
    return false;
  }
  return true;
}

FigueiredoJainResult FitFigueiredoJain(const FigueiredoJainOptions& o, const Eigen::MatrixXd& data) {
  std::string error;
  if (!o.IsValid(&error)) throw Error("gmm: " + error);
  FBM_CHECK(data.cols() >= 1 && data.allFinite());
  FigueiredoJainResult result;
  const Eigen::Index d = data.rows();
  const Support sup = MakeSupportWithRows(data, o.max_support_points);
  const Eigen::Index s = sup.x.cols();
  const double n = sup.n;
  result.num_points = static_cast<int>(data.cols());
  result.num_support_points = static_cast<int>(s);
  const double N = o.covariance == CovarianceType::kFull ? d + 0.5 * d * (d + 1) : 2.0 * d;
  // Never more than all the values: a lone component always keeps its support.
  const double min_support = std::min(o.min_support, n);

  // Data moments (weighted by counts) and the covariance floor.
  const Eigen::VectorXd mu = (sup.x.array().rowwise() * sup.count.transpose()).rowwise().sum() / n;
  Eigen::VectorXd var = ((sup.x.colwise() - mu).array().square().rowwise() * sup.count.transpose()).rowwise().sum() / n;
  if (sup.binned) {
    const Eigen::VectorXd w = sup.within * sup.count.matrix() / n;
    for (Eigen::Index k = 0; k < d; ++k) var[k] += w[k * d + k];
  }
  Eigen::VectorXd floor_var(d);
  for (Eigen::Index k = 0; k < d; ++k) {
    const double f = std::max(o.min_sd_absolute, o.min_sd_fraction * std::sqrt(var[k]));
    floor_var[k] = f * f;
  }

  // Initial components at distinct data points.
  std::vector<Eigen::Index> distinct;
  {
    std::vector<Eigen::Index> order(static_cast<std::size_t>(data.cols()));
    std::iota(order.begin(), order.end(), 0);
    std::mt19937_64 rng(o.seed);
    std::shuffle(order.begin(), order.end(), rng);
    for (Eigen::Index i : order) {
      bool seen = false;
      for (Eigen::Index j : distinct) seen |= data.col(i) == data.col(j);
      if (!seen) distinct.push_back(i);
      if (static_cast<int>(distinct.size()) == o.kmax) break;
    }
  }
  const int k = static_cast<int>(distinct.size());
  if (k < o.kmax) result.message = "only " + std::to_string(k) + " distinct values: kmax reduced to " + std::to_string(k);
  const int kmin = std::min(o.kmin, k);
  const double sigma2 = std::max(var.mean() / 10.0, floor_var.maxCoeff());
  State st;
  st.logp.resize(s, k);
  for (int m = 0; m < k; ++m) {
    st.alpha.push_back(1.0 / k);
    st.mean.push_back(data.col(distinct[m]));
    st.cov.push_back(sigma2 * Eigen::MatrixXd::Identity(d, d));
    LogDensity(sup, st.mean[m], st.cov[m], st.logp.col(m));
  }

  auto log_likelihood = [&](const State& x) {
    const double z = std::accumulate(x.alpha.begin(), x.alpha.end(), 0.0);
    Eigen::ArrayXd top = Eigen::ArrayXd::Constant(s, -INFINITY);
    for (int m = 0; m < k; ++m) {
      if (x.alpha[m] > 0) top = top.max(x.logp.col(m) + std::log(x.alpha[m] / z));
    }
    Eigen::ArrayXd sum = Eigen::ArrayXd::Zero(s);
    for (int m = 0; m < k; ++m) {
      if (x.alpha[m] > 0) sum += (x.logp.col(m) + std::log(x.alpha[m] / z) - top).exp();
    }
    return ((top + sum.log()) * sup.count).sum();
  };
  auto message_length = [&](const State& x, double ll) {
    const double z = std::accumulate(x.alpha.begin(), x.alpha.end(), 0.0);
    double sum_log = 0;
    int knz = 0;
    for (double a : x.alpha) {
      if (a > 0) {
        sum_log += std::log(n * (a / z) / 12.0);
        ++knz;
      }
    }
    if (o.message_length == FigueiredoJainCriterion::kReferenceCode) {
      // mixtures4.m: N/2 sum log alpha_m + (N + 1)/2 k log n - log p.
      return 0.5 * N * (sum_log - knz * std::log(n / 12.0)) + 0.5 * (N + 1) * knz * std::log(n) - ll;
    }
    return 0.5 * N * sum_log + 0.5 * knz * std::log(n / 12.0) + 0.5 * knz * (N + 1) - ll;
  };
  auto nonzero = [&](const State& x) { return static_cast<int>(std::count_if(x.alpha.begin(), x.alpha.end(), [](double a) { return a > 0; })); };

  // The exact log-likelihood of the raw values (binned fits are selected on it too).
  auto exact_log_likelihood = [&](const State& x) {
    if (s == data.cols()) return log_likelihood(x);
    const double z = std::accumulate(x.alpha.begin(), x.alpha.end(), 0.0);
    if (d == 1) {  // one pass, no temporaries: binned fits of large inputs end up here
      std::vector<double> weight, mean, var;
      for (int m = 0; m < k; ++m) {
        if (x.alpha[m] <= 0) continue;
        weight.push_back(x.alpha[m] / z);
        mean.push_back(x.mean[m][0]);
        var.push_back(x.cov[m](0, 0));
      }
      return MixtureLogLikelihood1d(weight, mean, var, std::span<const double>(data.data(), static_cast<std::size_t>(data.cols())));
    }
    Support raw;
    raw.x = data;
    raw.count = Eigen::ArrayXd::Ones(data.cols());
    raw.within = Eigen::MatrixXd::Zero(d * d, data.cols());
    Eigen::ArrayXd top = Eigen::ArrayXd::Constant(data.cols(), -INFINITY), sum = Eigen::ArrayXd::Zero(data.cols());
    std::vector<Eigen::ArrayXd> lp(k);
    for (int m = 0; m < k; ++m) {
      if (x.alpha[m] <= 0) continue;
      lp[m].resize(data.cols());
      LogDensity(raw, x.mean[m], x.cov[m], lp[m]);
      lp[m] += std::log(x.alpha[m] / z);
      top = top.max(lp[m]);
    }
    for (int m = 0; m < k; ++m) {
      if (x.alpha[m] > 0) sum += (lp[m] - top).exp();
    }
    return (top + sum.log()).sum();
  };

  double best_length = INFINITY;
  State best;
  double best_ll = 0;
  // Q(i, m) = exp(log N_m(x_i) + log alpha_m - scale_i) and total_i = sum_m Q(i, m), kept up to
  // date component by component (alpha unnormalised: responsibilities are ratios); the scale is
  // renewed every few sweeps against underflow.
  Eigen::ArrayXd scale(s), total(s), cw(s);
  Eigen::ArrayXXd q(s, k);
  auto rescale = [&] {
    scale = Eigen::ArrayXd::Constant(s, -INFINITY);
    for (int m = 0; m < k; ++m) {
      if (st.alpha[m] > 0) scale = scale.max(st.logp.col(m) + std::log(st.alpha[m]));
    }
    total = Eigen::ArrayXd::Zero(s);
    for (int m = 0; m < k; ++m) {
      if (st.alpha[m] > 0) {
        q.col(m) = st.logp.col(m) + std::log(st.alpha[m]);
        internal::ExpDifferenceArray(q.col(m).data(), scale.data(), q.col(m).data(), static_cast<std::size_t>(s));
        total += q.col(m);
      } else {
        q.col(m).setZero();
      }
    }
  };
  while (nonzero(st) >= kmin) {
    double previous = INFINITY;
    int sweeps = 0;
    double length = 0, ll = 0;
    rescale();
    while (true) {
      ++sweeps;
      if (sweeps % 16 == 0) rescale();
      for (int m = 0; m < k; ++m) {
        if (st.alpha[m] <= 0) continue;
        // Responsibilities of m under the current mixture.
        cw = q.col(m) / total.max(1e-300) * sup.count;  // count-weighted responsibilities of m
        const double support = cw.sum();
        // The MML weight update: fewer than N/2 points of support annihilate the component.
        const double new_alpha = support < min_support ? 0.0 : std::max(0.0, support - 0.5 * N) / n;
        total -= q.col(m);
        if (new_alpha <= 0) {
          st.alpha[m] = 0;
          q.col(m).setZero();
          if (nonzero(st) == 0) break;
          // The points this component explained may underflow under the old scale: renew it.
          rescale();
          continue;
        }
        st.alpha[m] = new_alpha;
        // M step of component m with weights cw.
        Eigen::MatrixXd c(d, d);
        if (d == 1) {
          const double mean = (cw * sup.x1).sum() / support;
          st.mean[m] = Eigen::VectorXd::Constant(1, mean);
          c(0, 0) = (cw * ((sup.x1 - mean).square() + sup.within1)).sum() / support;
        } else {
          st.mean[m] = (sup.x.array().rowwise() * cw.transpose()).rowwise().sum() / support;
          const Eigen::MatrixXd centred = sup.x.colwise() - st.mean[m];
          c = (centred.array().rowwise() * cw.transpose()).matrix() * centred.transpose() / support;
          if (sup.binned) c += Eigen::Map<const Eigen::MatrixXd>(Eigen::VectorXd(sup.within * cw.matrix()).data(), d, d) / support;
        }
        if (o.covariance == CovarianceType::kDiagonal) c = Eigen::MatrixXd(c.diagonal().asDiagonal());
        for (Eigen::Index r = 0; r < d; ++r) c(r, r) = std::max(c(r, r), floor_var[r]);
        st.cov[m] = c;
        LogDensity(sup, st.mean[m], st.cov[m], st.logp.col(m));
        q.col(m) = st.logp.col(m) + std::log(st.alpha[m]);
        internal::ExpDifferenceArray(q.col(m).data(), scale.data(), q.col(m).data(), static_cast<std::size_t>(s));
        total += q.col(m);
      }
      if (nonzero(st) == 0) break;
      const double z = std::accumulate(st.alpha.begin(), st.alpha.end(), 0.0);
      ll = ((scale + total.max(1e-300).log()) * sup.count).sum() - n * std::log(z);
      length = message_length(st, ll);
      if (std::abs(previous - length) < o.tolerance * std::abs(previous) || sweeps >= o.max_sweeps_per_level) break;
      previous = length;
    }
    if (nonzero(st) == 0) break;
    if (s != data.cols()) {
      ll = exact_log_likelihood(st);
      length = message_length(st, ll);
    }
    result.path.push_back({nonzero(st), length, sweeps});
    if (length < best_length) {
      best_length = length;
      best = st;  // a deep copy: State owns its vectors
      best_ll = ll;
    }
    if (nonzero(st) <= kmin) break;
    // Remove the weakest component and start again.
    int weakest = -1;
    for (int m = 0; m < k; ++m) {
      if (st.alpha[m] > 0 && (weakest < 0 || st.alpha[m] < st.alpha[weakest])) weakest = m;
    }
    st.alpha[weakest] = 0;
  }
  if (!std::isfinite(best_length)) {
    // Every component lost its support (values far apart with too few of them): one component
    // with the data's mean and (floored) variance.
    best = State{};
    best.alpha.assign(k, 0.0);
    best.mean.assign(k, mu);
    best.cov.assign(k, Eigen::MatrixXd(var.cwiseMax(floor_var).asDiagonal()));
    best.alpha[0] = 1.0;
    best.logp.resize(s, k);
    LogDensity(sup, best.mean[0], best.cov[0], best.logp.col(0));
    best_ll = exact_log_likelihood(best);
    best_length = message_length(best, best_ll);
    result.message += (result.message.empty() ? "" : "; ") + std::string("every component lost its support: one component");
  }
  const double z = std::accumulate(best.alpha.begin(), best.alpha.end(), 0.0);
  for (int m = 0; m < k; ++m) {
    if (best.alpha[m] <= 0) continue;
    result.mixture.weights.push_back(best.alpha[m] / z);
    result.mixture.means.push_back(best.mean[m]);
    result.mixture.covariances.push_back(best.cov[m]);
  }
  result.message_length = best_length;
  result.log_likelihood = best_ll;
  return result;
}

GaussianMixture ToGaussianMixture(const MultivariateMixture& m) {
  GaussianMixture g;
  for (int k = 0; k < m.NumComponents(); ++k) {
    FBM_CHECK(m.means[k].size() == 1);
    g.components.push_back({m.weights[k], m.means[k][0], std::sqrt(m.covariances[k](0, 0))});
  }
  g.SortByMean();
  return g;
}

}  // namespace fbm
