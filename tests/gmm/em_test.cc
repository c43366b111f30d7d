#include "fbm/gmm/em.h"

#include <random>

#include <gtest/gtest.h>

#include "fbm/gmm/mixture_fit.h"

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
