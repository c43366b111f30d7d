#include "fbm/gmm/figueiredo_jain.h"

#include <random>

#include <gtest/gtest.h>

#include "fbm/core/error.h"
#include "fbm/gmm/mixture_fit.h"

namespace fbm {
namespace {

Eigen::MatrixXd Sample1d(std::uint64_t seed, const std::vector<GaussianComponent>& truth, int n) {
  std::mt19937_64 rng(seed);
  std::vector<double> w;
  for (const auto& c : truth) w.push_back(c.weight);
  std::discrete_distribution<int> pick(w.begin(), w.end());
  std::normal_distribution<double> z;
  Eigen::MatrixXd x(1, n);
  for (int i = 0; i < n; ++i) {
    const auto& c = truth[pick(rng)];
    x(0, i) = c.mean + c.sd * z(rng);
  }
  return x;
}

// Three components 10 sd apart, 20 000 values (binned to 8 000 support points). With 1 000
// values the paper's rule keeps a spurious component of a handful of values in a quarter of the
// seeds (the MML cost N/2 log(n alpha / 12) is negative below 12 values); min_support = 12
// brings that to 7 % (experiment 01 reports both).
TEST(FigueiredoJain, RecoversWellSeparatedComponentsInAlmostEverySeed) {
  const std::vector<GaussianComponent> truth = {{0.3, 0, 1}, {0.4, 10, 1}, {0.3, 20, 1}};
  int right = 0;
  constexpr int kSeeds = 20;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    FigueiredoJainOptions o;
    o.seed = static_cast<std::uint64_t>(seed);
    const auto r = FitFigueiredoJain(o, Sample1d(seed, truth, 20000));
    if (r.mixture.NumComponents() != 3) continue;
    const GaussianMixture g = ToGaussianMixture(r.mixture);
    bool close = true;
    for (int k = 0; k < 3; ++k) close &= std::abs(g.components[k].mean - truth[k].mean) < 0.3;
    right += close;
  }
  EXPECT_GE(right, 0.95 * kSeeds);
}

TEST(FigueiredoJain, ReturnsTheBestLevelAsADeepCopy) {
  const auto x = Sample1d(3, {{0.5, 0, 1}, {0.5, 8, 1}}, 800);
  const auto r = FitFigueiredoJain({}, x);
  double best = INFINITY;
  int best_k = 0;
  for (const auto& step : r.path) {
    if (step.message_length < best) best = step.message_length, best_k = step.num_components;
  }
  EXPECT_EQ(r.message_length, best);
  EXPECT_EQ(r.mixture.NumComponents(), best_k);
  // The outer loop went on to a single component after the best; the result is not that state.
  EXPECT_EQ(r.path.back().num_components, 1);
  EXPECT_EQ(best_k, 2);
  // The returned mixture's own log-likelihood is the one reported.
  const GaussianMixture g = ToGaussianMixture(r.mixture);
  std::vector<double> v(x.data(), x.data() + x.size());
  EXPECT_NEAR(g.LogLikelihood(v), r.log_likelihood, 1e-6 * std::abs(r.log_likelihood));
}

TEST(FigueiredoJain, RobustToDegenerateInputs) {
  // All values equal: one component at the value with the floored sd.
  const auto equal = FitFigueiredoJain({}, Eigen::MatrixXd::Constant(1, 100, 4.5));
  ASSERT_EQ(equal.mixture.NumComponents(), 1);
  EXPECT_EQ(equal.mixture.means[0][0], 4.5);
  EXPECT_NE(equal.message.find("distinct"), std::string::npos);
  // Fewer points than kmax.
  Eigen::MatrixXd few(1, 4);
  few << 1, 2, 3, 10;
  EXPECT_LE(FitFigueiredoJain({}, few).mixture.NumComponents(), 4);
  // Quantised values (a 1 mm grid): no component collapses onto one grid value.
  Eigen::MatrixXd grid(1, 600);
  for (int i = 0; i < 600; ++i) grid(0, i) = i < 300 ? i % 3 : 40 + i % 5;
  const auto q = FitFigueiredoJain({}, grid);
  for (const auto& c : q.mixture.covariances) EXPECT_GT(c(0, 0), 0.0);
  EXPECT_TRUE(std::isfinite(q.message_length));
  EXPECT_EQ(q.mixture.NumComponents(), 2);
  FigueiredoJainOptions bad;
  bad.kmin = 3;
  bad.kmax = 2;
  EXPECT_THROW(FitFigueiredoJain(bad, grid), Error);
}

TEST(FigueiredoJain, TwoDimensionalFullAndDiagonal) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> z;
  Eigen::MatrixXd x(2, 1500);
  for (int i = 0; i < 1500; ++i) {
    const bool a = i % 3 != 0;
    const double u = z(rng), v = z(rng);
    x.col(i) = a ? Eigen::Vector2d(u, 0.8 * u + 0.3 * v) : Eigen::Vector2d(8 + u, -6 + v);
  }
  const auto full = FitFigueiredoJain({}, x);
  ASSERT_EQ(full.mixture.NumComponents(), 2);
  int correlated = full.mixture.means[0].norm() < full.mixture.means[1].norm() ? 0 : 1;
  EXPECT_NEAR(full.mixture.covariances[correlated](0, 1), 0.8, 0.15);
  FigueiredoJainOptions diag;
  diag.covariance = CovarianceType::kDiagonal;
  const auto d = FitFigueiredoJain(diag, x);
  for (const auto& c : d.mixture.covariances) EXPECT_EQ(c(0, 1), 0.0);
  EXPECT_GE(d.mixture.NumComponents(), 2);  // a correlated cluster may need two diagonal ones
}

TEST(FigueiredoJain, BinningLargeInputsSelectsLikeTheExactFit) {
  const auto x = Sample1d(9, {{0.3, 2, 0.5}, {0.4, 10, 1}, {0.3, 25, 3}}, 60000);
  const auto binned = FitFigueiredoJain({}, x);
  EXPECT_EQ(binned.num_support_points, 8000);
  EXPECT_EQ(binned.mixture.NumComponents(), 3);
}

TEST(FigueiredoJain, SameSeedSameFit) {
  const auto x = Sample1d(4, {{0.5, 0, 1}, {0.5, 5, 1}}, 500);
  const auto a = FitFigueiredoJain({}, x), b = FitFigueiredoJain({}, x);
  EXPECT_EQ(a.message_length, b.message_length);
  EXPECT_EQ(a.mixture.means[0], b.mixture.means[0]);
}

TEST(FigueiredoJain, IsASelectorOfFitMixture) {
  MixtureFitOptions o;
  ASSERT_TRUE(ParseMixtureSelector("fj", &o));
  const auto x = Sample1d(6, {{0.5, 0, 1}, {0.5, 12, 1}}, 400);
  const MixtureFit f = FitMixture(o, std::vector<double>(x.data(), x.data() + x.size()));
  EXPECT_EQ(f.mixture.NumComponents(), 2);
  EXPECT_EQ(f.criterion.size(), f.criterion_k.size());
  EXPECT_FALSE(f.criterion.empty());
}

TEST(FigueiredoJain, MessageLengthOfOneComponentByHand) {
  // With one component (alpha = 1) the paper's L is N/2 log(n/12) + 1/2 log(n/12) + (N+1)/2 - log p,
  // the reference code's (N+1)/2 log n - log p; N = 2 in 1-D.
  const auto x = Sample1d(8, {{1.0, 3, 2}}, 500);
  for (auto crit : {FigueiredoJainCriterion::kPaper, FigueiredoJainCriterion::kReferenceCode}) {
    FigueiredoJainOptions o;
    o.kmax = 1;
    o.message_length = crit;
    const auto r = FitFigueiredoJain(o, x);
    const double n = 500, N = 2;
    const double expected = crit == FigueiredoJainCriterion::kPaper
                                ? N / 2 * std::log(n / 12) + 0.5 * std::log(n / 12) + (N + 1) / 2 - r.log_likelihood
                                : (N + 1) / 2 * std::log(n) - r.log_likelihood;
    EXPECT_NEAR(r.message_length, expected, 1e-9 * std::abs(expected));
    // And the single component is the sample's mean and (biased) variance.
    double mean = 0, var = 0;
    for (int i = 0; i < 500; ++i) mean += x(0, i) / n;
    for (int i = 0; i < 500; ++i) var += (x(0, i) - mean) * (x(0, i) - mean) / n;
    EXPECT_NEAR(r.mixture.means[0][0], mean, 1e-9);
    EXPECT_NEAR(r.mixture.covariances[0](0, 0), var, 1e-9);
  }
}

}  // namespace
}  // namespace fbm

namespace fbm {
namespace {

// Three well-separated 2-D components (unit covariance, 8 sd apart).
Eigen::MatrixXd Sample2d(std::uint64_t seed, int n) {
  std::mt19937_64 rng(seed);
  std::discrete_distribution<int> pick({0.3, 0.4, 0.3});
  std::normal_distribution<double> z;
  const Eigen::Vector2d means[] = {{0, 0}, {8, 0}, {0, 8}};
  Eigen::MatrixXd x(2, n);
  for (int i = 0; i < n; ++i) x.col(i) = means[pick(rng)] + Eigen::Vector2d(z(rng), z(rng));
  return x;
}

TEST(FigueiredoJain, BinnedTwoDimensionalFitsRecoverWellSeparatedComponents) {
  // k-d tree cells of equal count stand for the points; the well-separated case is recovered
  // in at least 95 % of seeds, with the means within 0.1 of the truth.
  constexpr int kSeeds = 20;
  int right = 0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    FigueiredoJainOptions o;
    o.seed = static_cast<std::uint64_t>(seed);
    o.max_support_points = 1024;
    const auto r = FitFigueiredoJain(o, Sample2d(static_cast<std::uint64_t>(seed), 20000));
    ASSERT_EQ(r.num_support_points, 1024);
    if (r.mixture.NumComponents() != 3) continue;
    int close = 0;
    for (const Eigen::Vector2d& truth : {Eigen::Vector2d(0, 0), Eigen::Vector2d(8, 0), Eigen::Vector2d(0, 8)}) {
      for (const auto& m : r.mixture.means) close += (m - truth).norm() < 0.1;
    }
    right += close == 3;
  }
  EXPECT_GE(right, 0.95 * kSeeds);
}

TEST(FigueiredoJain, BinnedAndExactTwoDimensionalFitsAgree) {
  // The reference code's criterion: eq. (17) keeps thin spurious components on the raw points
  // here (at 6 000 points k = 8, 1.3 nats better than k = 3), which is the criterion's doing, not the binning's.
  const Eigen::MatrixXd x = Sample2d(7, 6000);
  FigueiredoJainOptions exact, binned;
  exact.max_support_points = 0;
  binned.max_support_points = 512;
  exact.message_length = binned.message_length = FigueiredoJainCriterion::kReferenceCode;
  const auto a = FitFigueiredoJain(exact, x), b = FitFigueiredoJain(binned, x);
  ASSERT_EQ(a.mixture.NumComponents(), 3);
  ASSERT_EQ(b.mixture.NumComponents(), 3);
  // The binned fit's log-likelihood is re-evaluated on the raw points: comparable, and close.
  EXPECT_NEAR(a.log_likelihood, b.log_likelihood, 1e-3 * std::abs(a.log_likelihood));
  for (const auto& ma : a.mixture.means) {
    double nearest = INFINITY;
    for (const auto& mb : b.mixture.means) nearest = std::min(nearest, (ma - mb).norm());
    EXPECT_LT(nearest, 0.1);
  }
  for (int k = 0; k < 3; ++k) {
    // Within-cell covariances are added back: the component covariances stay near the identity
    // (without them they shrink by the cells' spread, about 0.3 here).
    EXPECT_NEAR(b.mixture.covariances[k](0, 0), 1.0, 0.2);
    EXPECT_NEAR(b.mixture.covariances[k](1, 1), 1.0, 0.2);
  }
}

TEST(FigueiredoJain, ReferenceCodeCriterionIsASelector) {
  MixtureFitOptions o;
  ASSERT_TRUE(ParseMixtureSelector("fj-code", &o));
  EXPECT_EQ(o.selector, MixtureSelector::kFigueiredoJain);
  EXPECT_EQ(o.fj_criterion, FigueiredoJainCriterion::kReferenceCode);
  EXPECT_EQ(o.SelectorName(), "fj-code");
  ASSERT_TRUE(ParseMixtureSelector("fj", &o));
  EXPECT_EQ(o.fj_criterion, FigueiredoJainCriterion::kPaper);
  EXPECT_EQ(o.SelectorName(), "fj");
  // The two criteria differ by a known amount on one component: (N + 1)/2 log n - the paper's
  // N/2 log(n/12) + 1/2 log(n/12) + (N + 1)/2 with N = 2, here through FitMixture's criterion.
  const auto x = Sample1d(11, {{1.0, 0, 1}}, 300);
  const std::vector<double> v(x.data(), x.data() + x.size());
  MixtureFitOptions paper, code;
  ASSERT_TRUE(ParseMixtureSelector("fj", &paper));
  ASSERT_TRUE(ParseMixtureSelector("fj-code", &code));
  paper.kmax = code.kmax = 1;
  const double n = 300;
  const double expected = 1.5 * std::log(n) - (1.5 * std::log(n / 12.0) + 1.5);
  EXPECT_NEAR(FitMixture(code, v).criterion.back() - FitMixture(paper, v).criterion.back(), expected, 1e-6);
}

}  // namespace
}  // namespace fbm
