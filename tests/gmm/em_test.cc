#include "fbm/gmm/em.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <span>

#include <gtest/gtest.h>

#include "fbm/gmm/mixture_fit.h"
#include "fbm/gmm/threshold.h"

namespace fbm {
namespace {

std::vector<double> Sample(std::uint64_t seed, const std::vector<GaussianComponent>& truth, int n) {
  std::mt19937_64 rng(seed);
  std::vector<double> w;
  for (const auto& c : truth) w.push_back(c.weight);
  std::discrete_distribution<int> pick(w.begin(), w.end());
  std::normal_distribution<double> z;
  std::vector<double> x(n);
  for (double& v : x) {
    const auto& c = truth[pick(rng)];
    v = c.mean + c.sd * z(rng);
  }
  return x;
}

// The blocked, vectorised log-likelihood against independent sums, value by value: with three
// components the textbook sum of the densities (std::exp, then std::log); with one, the closed
// form -z^2 / 2 - log(sd sqrt(2 pi)), finite where every density underflows (values hundreds of
// sd away). 1 000 values: blocks of 256 end inside the data.
TEST(MixtureLogLikelihood, MatchesDirectSums) {
  const std::vector<GaussianComponent> truth = {{0.2, -3.0, 0.2}, {0.5, 4.0, 1.5}, {0.3, 400.0, 30.0}};
  const auto x = Sample(7, truth, 1000);
  GaussianMixture three, one;
  three.components = truth;
  one.components = {{1.0, -3.0, 0.2}};
  double direct3 = 0, direct1 = 0;
  for (double v : x) {
    double density = 0;
    for (const auto& c : truth) {
      density += c.weight / (c.sd * std::sqrt(2 * M_PI)) * std::exp(-0.5 * (v - c.mean) * (v - c.mean) / (c.sd * c.sd));
    }
    direct3 += std::log(density);
    const double z = (v + 3.0) / 0.2;
    direct1 += -0.5 * z * z - std::log(0.2 * std::sqrt(2 * M_PI));
  }
  EXPECT_NEAR(three.LogLikelihood(x), direct3, 1e-12 * std::abs(direct3));
  EXPECT_NEAR(one.LogLikelihood(x), direct1, 1e-12 * std::abs(direct1));
  // Split anywhere, the parts add up to the whole.
  const std::span<const double> all(x);
  EXPECT_NEAR(three.LogLikelihood(all.first(300)) + three.LogLikelihood(all.subspan(300)), direct3, 1e-12 * std::abs(direct3));
}

TEST(Em, RecoversTwoSeparatedComponents) {
  const std::vector<GaussianComponent> truth = {{0.3, 2.0, 0.5}, {0.7, 20.0, 3.0}};
  const auto x = Sample(1, truth, 4000);
  const EmResult r = FitGaussianMixtureEm({}, x, 2);
  ASSERT_EQ(r.mixture.NumComponents(), 2);
  EXPECT_TRUE(r.converged);
  // Sampling error of the mean with 1200 and 2800 points: < 4 standard errors.
  EXPECT_NEAR(r.mixture.components[0].mean, 2.0, 4 * 0.5 / std::sqrt(1200.0));
  EXPECT_NEAR(r.mixture.components[1].mean, 20.0, 4 * 3.0 / std::sqrt(2800.0));
  EXPECT_NEAR(r.mixture.components[0].weight, 0.3, 0.03);
  EXPECT_NEAR(r.mixture.components[1].sd, 3.0, 0.2);
  EXPECT_NEAR(r.log_likelihood, r.mixture.LogLikelihood(x), 1e-6 * std::abs(r.log_likelihood));
}

// Above 8 000 values EM runs on 8 000 equal-count bins. Checked against the raw-value fit, with
// bins of 10 values as the default makes of 80 000 (4 000 bins) on 40 000 values of the mixtures R^E
// takes (well separated; overlapping; unequal weights; a
// lognormal rigid population with a heavy tail): the same BIC selection, the components within
// 0.05 of their sd in mean and 5 % in sd and weight, the crossing o(g1, g2) within 0.05 sd1 (it
// lies in the tails between the components, where the bins summarise least),
// and the reported log-likelihood that of the raw values.
TEST(Em, BinnedFitsMatchRawFits) {
  const std::vector<std::vector<GaussianComponent>> cases = {
      {{0.3, 2.0, 0.5}, {0.4, 10.0, 1.0}, {0.3, 25.0, 3.0}},
      {{0.5, 5.0, 1.0}, {0.5, 8.0, 1.5}},
      {{0.05, 3.0, 0.4}, {0.95, 60.0, 20.0}}};
  for (std::size_t c = 0; c <= cases.size(); ++c) {
    std::vector<double> x;
    if (c < cases.size()) {
      x = Sample(7 + c, cases[c], 40000);
    } else {  // log R^E-like: a lognormal rigid population and a wide jointed one
      x = Sample(11, {{0.1, std::log(2.0), 0.4}, {0.9, std::log(80.0), 0.8}}, 40000);
    }
    MixtureFitOptions raw_options, binned_options;
    raw_options.em.max_support_points = 0;
    binned_options.em.max_support_points = 4000;
    const MixtureFit raw = FitMixture(raw_options, x), binned = FitMixture(binned_options, x);
    SCOPED_TRACE("case " + std::to_string(c));
    ASSERT_EQ(binned.mixture.NumComponents(), raw.mixture.NumComponents());
    for (int j = 0; j < raw.mixture.NumComponents(); ++j) {
      const auto &a = raw.mixture.components[j], &b = binned.mixture.components[j];
      EXPECT_NEAR(b.mean, a.mean, 0.05 * a.sd) << j;
      EXPECT_NEAR(b.sd, a.sd, 0.05 * a.sd) << j;
      EXPECT_NEAR(b.weight, a.weight, 0.05 * a.weight) << j;
    }
    if (raw.mixture.NumComponents() >= 2) {
      const auto& g = raw.mixture.components;
      const auto& h = binned.mixture.components;
      bool found_h = false, found_g = false;
      EXPECT_NEAR(WeightedDensityCrossing(h[0], h[1], &found_h), WeightedDensityCrossing(g[0], g[1], &found_g), 0.05 * g[0].sd);
      EXPECT_EQ(found_h, found_g);
    }
    EXPECT_NEAR(binned.log_likelihood, binned.mixture.LogLikelihood(x), 1e-9 * std::abs(binned.log_likelihood));
  }
}

// SQUAREM has plain EM's fixed points: run both to a tight tolerance from the same start on
// overlapping and separated mixtures (k = 2 to one more than the truth, where EM crawls): the log-likelihoods agree, the
// fits of the true number of components agree to well below the sampling error (with more
// components the likelihood has flat ridges along which neither has a unique end), and SQUAREM
// takes fewer than half the steps in total.
TEST(Em, SquaremReachesPlainEmsFixedPoint) {
  const std::vector<std::vector<GaussianComponent>> cases = {
      {{0.5, 5.0, 1.0}, {0.5, 7.0, 1.5}},
      {{0.3, 2.0, 0.5}, {0.4, 10.0, 1.0}, {0.3, 25.0, 3.0}},
      {{0.1, 1.0, 0.3}, {0.3, 3.0, 1.0}, {0.6, 8.0, 4.0}}};
  int plain_steps = 0, squarem_steps = 0;
  for (std::size_t c = 0; c < cases.size(); ++c) {
    const auto x = Sample(21 + c, cases[c], 3000);
    for (int k = 2; k <= static_cast<int>(cases[c].size()) + 1; ++k) {
      EmOptions plain, fast;
      plain.acceleration = EmAcceleration::kNone;
      fast.acceleration = EmAcceleration::kSquarem;
      plain.tolerance = fast.tolerance = 1e-9;
      plain.max_iterations = fast.max_iterations = 20000;
      plain.num_starts = fast.num_starts = 1;  // the same deterministic start
      EmResult a = FitGaussianMixtureEm(plain, x, k), b = FitGaussianMixtureEm(fast, x, k);
      SCOPED_TRACE("case " + std::to_string(c) + " k " + std::to_string(k));
      ASSERT_TRUE(a.converged);
      ASSERT_TRUE(b.converged);
      plain_steps += a.iterations;
      squarem_steps += b.iterations;
      EXPECT_NEAR(b.log_likelihood, a.log_likelihood, 1e-6 * x.size());
      if (k != static_cast<int>(cases[c].size())) continue;
      // At the true k both run on to the fixed point itself (plain EM stops early on a crawl).
      plain.tolerance = fast.tolerance = 1e-13;
      plain.max_iterations = fast.max_iterations = 200000;
      a = FitGaussianMixtureEm(plain, x, k);
      b = FitGaussianMixtureEm(fast, x, k);
      ASSERT_EQ(a.mixture.NumComponents(), b.mixture.NumComponents());
      for (int j = 0; j < a.mixture.NumComponents(); ++j) {
        const GaussianComponent &p = a.mixture.components[j], &q = b.mixture.components[j];
        const double n = p.weight * static_cast<double>(x.size());
        const double se = p.sd / std::sqrt(n);  // of the mean; the sd's is about se / sqrt(2)
        EXPECT_NEAR(q.mean, p.mean, 0.01 * se);
        EXPECT_NEAR(q.sd, p.sd, 0.01 * se);
        EXPECT_NEAR(q.weight, p.weight, 0.01 * std::sqrt(p.weight * (1 - p.weight) / static_cast<double>(x.size())));
      }
    }
  }
  EXPECT_LT(squarem_steps, plain_steps / 2) << "plain " << plain_steps << ", SQUAREM " << squarem_steps;
}

TEST(MixtureFit, ThreadCountDoesNotChangeTheFit) {
  const auto x = Sample(4, {{0.3, 2.0, 0.5}, {0.4, 10.0, 1.0}, {0.3, 25.0, 3.0}}, 2000);
  MixtureFitOptions one, two;
  one.num_threads = 1;
  two.num_threads = 2;
  const MixtureFit a = FitMixture(one, x), b = FitMixture(two, x);
  EXPECT_EQ(a.criterion, b.criterion);
  ASSERT_EQ(a.mixture.NumComponents(), b.mixture.NumComponents());
  for (int j = 0; j < a.mixture.NumComponents(); ++j) EXPECT_EQ(a.mixture.components[j].mean, b.mixture.components[j].mean);
}

// The fits of several k at once (their starts as separate jobs, the scratch of one run reused by
// the next on its thread) are each k's own fit to the bit, on values and on bins, plain and
// SQUAREM, on one thread and on all, with the ks in any order.
TEST(Em, SeveralKAtOnceAreEachKsOwnFit) {
  for (int n : {2000, 12000}) {
    const auto x = Sample(6, {{0.3, 2.0, 0.5}, {0.4, 10.0, 1.0}, {0.3, 25.0, 3.0}}, n);
    std::vector<double> sorted = x;
    std::sort(sorted.begin(), sorted.end());
    for (EmAcceleration acceleration : {EmAcceleration::kNone, EmAcceleration::kSquarem}) {
      EmOptions o;
      o.acceleration = acceleration;
      o.seed = 3;
      const std::vector<int> ks = {3, 1, 6, 2};
      for (int threads : {1, 0}) {
        const std::vector<EmResult> all = FitGaussianMixturesEm(o, x, sorted, ks, threads);
        ASSERT_EQ(all.size(), ks.size());
        for (std::size_t i = 0; i < ks.size(); ++i) {
          const EmResult one = FitGaussianMixtureEm(o, x, ks[i]);
          const EmResult& r = all[i];
          SCOPED_TRACE(testing::Message() << n << " values, k " << ks[i] << ", threads " << threads);
          EXPECT_EQ(r.log_likelihood, one.log_likelihood);
          EXPECT_EQ(r.iterations, one.iterations);
          EXPECT_EQ(r.converged, one.converged);
          EXPECT_EQ(r.num_support_points, one.num_support_points);
          ASSERT_EQ(r.mixture.NumComponents(), one.mixture.NumComponents());
          for (int j = 0; j < r.mixture.NumComponents(); ++j) {
            EXPECT_EQ(r.mixture.components[j].weight, one.mixture.components[j].weight);
            EXPECT_EQ(r.mixture.components[j].mean, one.mixture.components[j].mean);
            EXPECT_EQ(r.mixture.components[j].sd, one.mixture.components[j].sd);
          }
        }
      }
    }
  }
}

TEST(Em, SameSeedSameFit) {
  const auto x = Sample(2, {{0.5, 0.0, 1.0}, {0.5, 3.0, 1.0}}, 500);
  EmOptions o;
  o.seed = 9;
  const EmResult a = FitGaussianMixtureEm(o, x, 3), b = FitGaussianMixtureEm(o, x, 3);
  ASSERT_EQ(a.mixture.NumComponents(), b.mixture.NumComponents());
  for (int k = 0; k < a.mixture.NumComponents(); ++k) {
    EXPECT_EQ(a.mixture.components[k].mean, b.mixture.components[k].mean);
    EXPECT_EQ(a.mixture.components[k].sd, b.mixture.components[k].sd);
  }
}

TEST(Em, AllValuesEqualGiveTheFloor) {
  const std::vector<double> x(50, 4.25);
  const EmResult r = FitGaussianMixtureEm({}, x, 1);
  ASSERT_EQ(r.mixture.NumComponents(), 1);
  EXPECT_EQ(r.mixture.components[0].mean, 4.25);
  EXPECT_EQ(r.mixture.components[0].sd, EmOptions{}.min_sd_absolute);  // data sd is 0
}

TEST(Em, QuantisedValuesDoNotCollapse) {
  // Values on a 1 mm grid: without a floor a component would sit on one grid value.
  std::vector<double> x;
  for (int i = 0; i < 200; ++i) x.push_back(static_cast<double>(i % 3));
  for (int i = 0; i < 200; ++i) x.push_back(50.0 + static_cast<double>(i % 5));
  const EmResult r = FitGaussianMixtureEm({}, x, 4);
  for (const auto& c : r.mixture.components) EXPECT_GE(c.sd, SdFloor({}, x));
  EXPECT_TRUE(std::isfinite(r.log_likelihood));
}

TEST(MixtureFit, BicChoosesTheTrueNumberWhenSeparated) {
  MixtureFitOptions bic;
  bic.selector = MixtureSelector::kBic;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const auto two = Sample(seed, {{0.4, 0.0, 1.0}, {0.6, 12.0, 1.5}}, 600);
    EXPECT_EQ(FitMixture(bic, two).mixture.NumComponents(), 2) << seed;
    const auto one = Sample(seed, {{1.0, 5.0, 2.0}}, 600);
    EXPECT_EQ(FitMixture(bic, one).mixture.NumComponents(), 1) << seed;
  }
}

TEST(MixtureFit, DegenerateInputs) {
  const MixtureFit empty = FitMixture({}, std::vector<double>{});
  EXPECT_TRUE(empty.mixture.components.empty());
  EXPECT_EQ(empty.message, "no values to fit");
  MixtureFitOptions one_each;
  one_each.selector = MixtureSelector::kBic;
  one_each.min_values_per_component = 1;
  const MixtureFit few = FitMixture(one_each, std::vector<double>{1, 1, 2});  // 2 distinct values
  EXPECT_LE(few.mixture.NumComponents(), 2);
  EXPECT_EQ(few.criterion.size(), 2u);
  EXPECT_EQ(few.criterion_k, (std::vector<int>{1, 2}));
  EXPECT_NE(few.message.find("2 distinct"), std::string::npos);
  std::vector<double> small(36);
  for (std::size_t i = 0; i < small.size(); ++i) small[i] = static_cast<double>(i * i % 17);
  MixtureFitOptions bic;
  bic.selector = MixtureSelector::kBic;
  const MixtureFit capped = FitMixture(bic, small);  // 36 values: at most 3 components
  EXPECT_EQ(capped.criterion.size(), 3u);
  EXPECT_NE(capped.message.find("at most 3"), std::string::npos);
  MixtureFitOptions fixed;
  ASSERT_TRUE(ParseMixtureSelector("fixed:3", &fixed));
  EXPECT_EQ(fixed.SelectorName(), "fixed:3");
  const auto x = Sample(4, {{0.3, 0, 1}, {0.3, 10, 1}, {0.4, 20, 1}}, 600);
  EXPECT_EQ(FitMixture(fixed, x).mixture.NumComponents(), 3);
  EXPECT_TRUE(FitMixture(fixed, x).criterion.empty());
  EXPECT_FALSE(ParseMixtureSelector("fixed:0", &fixed));
  EXPECT_FALSE(ParseMixtureSelector("hannan-quinn", &fixed));
  EXPECT_TRUE(ParseMixtureSelector("aic", &fixed));
  EXPECT_EQ(fixed.SelectorName(), "aic");
}

}  // namespace
}  // namespace fbm
