// Experiment 01: how often do the mixture selectors recover the true number of components, and
// how far are mu1 and o(g1, g2) of eq. (5) from the truth? Samples from known mixtures (well
// separated, overlapping, unequal weights, heavy tails; 1-D and 2-D), several sizes, many
// seeds. Writes results/01_gmm_selection/table.csv and run.json.
//
//   fbm_exp01_gmm_selection [--out DIR] [--seeds N] [--large-seeds N] [--threads N]
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "fbm/gmm/em.h"
#include "fbm/gmm/figueiredo_jain.h"
#include "fbm/gmm/mixture_fit.h"
#include "fbm/gmm/threshold.h"
#include "experiments/common/experiment_support.h"
#include "fbm/io/file.h"

namespace {

using fbm::experiments::Quantile;
using fbm::experiments::Wilson;

struct Case {
  std::string name;
  int dims;
  bool student_t;  // heavy tails: t with 3 degrees of freedom instead of a Gaussian
  std::vector<double> weights;
  std::vector<std::vector<double>> means;  // per component, dims
};

std::vector<Case> Cases() {
  return {
      {"separated", 1, false, {0.3, 0.4, 0.3}, {{0}, {10}, {20}}},
      {"overlapping", 1, false, {0.5, 0.5}, {{0}, {2.5}}},
      {"unequal", 1, false, {0.9, 0.1}, {{0}, {6}}},
      {"heavy_tails", 1, true, {0.5, 0.5}, {{0}, {10}}},
      {"separated_2d", 2, false, {0.3, 0.4, 0.3}, {{0, 0}, {8, 0}, {0, 8}}},
      {"overlapping_2d", 2, false, {0.5, 0.5}, {{0, 0}, {2.5, 0}}},
  };
}

Eigen::MatrixXd Sample(const Case& c, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::discrete_distribution<int> pick(c.weights.begin(), c.weights.end());
  std::normal_distribution<double> z;
  std::student_t_distribution<double> t(3.0);
  Eigen::MatrixXd x(c.dims, n);
  for (int i = 0; i < n; ++i) {
    const int k = pick(rng);
    for (int d = 0; d < c.dims; ++d) x(d, i) = c.means[k][d] + (c.student_t ? t(rng) : z(rng));
  }
  return x;
}

// mu1 and o of the true 1-D mixture (unit scale components).
std::pair<double, double> TrueMuO(const Case& c) {
  fbm::GaussianMixture g;
  for (std::size_t k = 0; k < c.weights.size(); ++k) g.components.push_back({c.weights[k], c.means[k][0], 1.0});
  g.SortByMean();
  const fbm::ThresholdResult t = fbm::ComputeThreshold(g, 1.0);
  return {t.mu1, t.crossing};
}

struct Outcome {
  int k = 0;
  double mu1 = NAN, o = NAN;
};

Outcome FromMixture(const fbm::GaussianMixture& g) {
  const fbm::ThresholdResult t = fbm::ComputeThreshold(g, 1.0);
  return {g.NumComponents(), t.mu1, t.crossing};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"experiment 01: mixture model selection against known mixtures"};
  std::string out = "results/01_gmm_selection";
  int seeds = 200, large_seeds = 50, threads = 2;
  std::vector<int> sizes = {100, 1000, 10000, 100000, 500000};
  int em_max_size = 10000;
  int max_2d_size = 10000;
  app.add_option("--out", out)->capture_default_str();
  app.add_option("--seeds", seeds, "seeds per condition up to 10 000 values")->capture_default_str();
  app.add_option("--large-seeds", large_seeds, "seeds per condition above 10 000 values")->capture_default_str();
  app.add_option("--sizes", sizes)->capture_default_str();
  app.add_option("--em-max-size", em_max_size, "largest size BIC/AIC (EM on raw values) are run at")->capture_default_str();
  app.add_option("--max-2d-size", max_2d_size, "largest size of the 2-D cases")->capture_default_str();
  int support_2d = 8000;
  app.add_option("--support-2d", support_2d, "FJ's support points (k-d cells) for 2-D cases larger than this")
      ->capture_default_str();
  app.add_option("--threads", threads)->capture_default_str();
  std::vector<std::string> only_cases;
  app.add_option("--cases", only_cases, "run only these cases (default: all)");
  CLI11_PARSE(app, argc, argv);
  const std::string revision = fbm::experiments::GitRevision(FBM_SOURCE_DIR);  // of the code that runs

  struct Task {
    int c, size;
    std::uint64_t seed;
  };
  const auto cases = Cases();
  std::vector<Task> tasks;
  for (int c = 0; c < static_cast<int>(cases.size()); ++c) {
    for (int size : sizes) {
      if (cases[c].dims > 1 && size > max_2d_size) continue;
      if (!only_cases.empty() && std::find(only_cases.begin(), only_cases.end(), cases[c].name) == only_cases.end()) continue;
      const int n_seeds = size > 10000 ? large_seeds : seeds;
      for (int s = 1; s <= n_seeds; ++s) tasks.push_back({c, size, static_cast<std::uint64_t>(s)});
    }
  }
  // (case, size, method) -> outcomes
  std::map<std::tuple<int, int, std::string>, std::vector<Outcome>> results;
  std::mutex mu;
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    while (true) {
      const std::size_t i = next.fetch_add(1);
      if (i >= tasks.size()) return;
      const Task& t = tasks[i];
      const Case& c = cases[t.c];
      // Each (case, size, seed) has its own data stream: seed x 1000003 + size + case.
      const Eigen::MatrixXd x = Sample(c, t.size, t.seed * 1000003ULL + t.size * 17ULL + t.c);
      std::vector<std::pair<std::string, Outcome>> got;
      using Crit = fbm::FigueiredoJainCriterion;
      for (const auto& [name, ms, cov, crit] :
           {std::tuple{"fj", 0.0, fbm::CovarianceType::kFull, Crit::kPaper},
            std::tuple{"fj_reference_code", 0.0, fbm::CovarianceType::kFull, Crit::kReferenceCode},
            std::tuple{"fj_min_support_12", 12.0, fbm::CovarianceType::kFull, Crit::kPaper},
            std::tuple{"fj_diagonal", 0.0, fbm::CovarianceType::kDiagonal, Crit::kPaper}}) {
        if (c.dims == 1 && cov == fbm::CovarianceType::kDiagonal) continue;
        fbm::FigueiredoJainOptions o;
        o.seed = t.seed;
        if (c.dims > 1) o.max_support_points = support_2d;
        o.min_support = ms;
        o.covariance = cov;
        o.message_length = crit;
        const auto r = fbm::FitFigueiredoJain(o, x);
        Outcome oc;
        oc.k = r.mixture.NumComponents();
        if (c.dims == 1) oc = FromMixture(fbm::ToGaussianMixture(r.mixture));
        got.emplace_back(name, oc);
      }
      if (c.dims == 1 && t.size <= em_max_size) {
        // BIC and AIC select among the same EM fits.
        const std::vector<double> v(x.data(), x.data() + x.size());
        fbm::EmOptions em;
        em.seed = t.seed;
        double best_bic = INFINITY, best_aic = INFINITY;
        fbm::GaussianMixture bic, aic;
        const int kmax = std::min(6, std::max(1, t.size / 10));
        for (int k = 1; k <= kmax; ++k) {
          const fbm::EmResult r = fbm::FitGaussianMixtureEm(em, v, k);
          const double p = 3.0 * k - 1.0;
          const double b = -2 * r.log_likelihood + p * std::log(static_cast<double>(t.size));
          const double a = -2 * r.log_likelihood + 2 * p;
          if (b < best_bic) best_bic = b, bic = r.mixture;
          if (a < best_aic) best_aic = a, aic = r.mixture;
        }
        got.emplace_back("bic", FromMixture(bic));
        got.emplace_back("aic", FromMixture(aic));
      }
      std::lock_guard<std::mutex> lock(mu);
      for (auto& [name, oc] : got) results[{t.c, t.size, name}].push_back(oc);
    }
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();

  std::string csv =
      "case,dims,size,method,seeds,true_k,recovered,recovery_rate,recovery_ci95_low,recovery_ci95_high,"
      "median_k,mu1_abs_error_median,mu1_abs_error_p95,o_abs_error_median,o_abs_error_p95\n";
  for (const auto& [key, outcomes] : results) {
    const auto& [ci, size, method] = key;
    const Case& c = cases[ci];
    const int true_k = static_cast<int>(c.weights.size());
    int right = 0;
    std::vector<double> ks, e_mu, e_o;
    const auto [mu1, o] = c.dims == 1 ? TrueMuO(c) : std::pair<double, double>{NAN, NAN};
    for (const auto& oc : outcomes) {
      right += oc.k == true_k;
      ks.push_back(oc.k);
      e_mu.push_back(std::abs(oc.mu1 - mu1));
      e_o.push_back(std::abs(oc.o - o));
    }
    const auto [lo, hi] = Wilson(right, static_cast<int>(outcomes.size()));
    char line[512];
    std::snprintf(line, sizeof line, "%s,%d,%d,%s,%zu,%d,%d,%.4f,%.4f,%.4f,%.1f,%.4g,%.4g,%.4g,%.4g\n", c.name.c_str(),
                  c.dims, size, method.c_str(), outcomes.size(), true_k, right,
                  static_cast<double>(right) / outcomes.size(), lo, hi, Quantile(ks, 0.5), Quantile(e_mu, 0.5),
                  Quantile(e_mu, 0.95), Quantile(e_o, 0.5), Quantile(e_o, 0.95));
    csv += line;
  }
  std::filesystem::create_directories(out);
  fbm::WriteFileAtomically(out + "/table.csv", csv);
  nlohmann::json run = {{"experiment", "01_gmm_selection"},
                        {"seeds", seeds},
                        {"large_seeds", large_seeds},
                        {"sizes", sizes},
                        {"em_max_size", em_max_size},
                        {"max_2d_size", max_2d_size},
                        {"support_2d", support_2d},
                        {"only_cases", only_cases},
                        {"fj", {{"kmax", 10}, {"tolerance", fbm::FigueiredoJainOptions{}.tolerance},
                                {"max_support_points", fbm::FigueiredoJainOptions{}.max_support_points}}},
                        {"em", {{"starts", fbm::EmOptions{}.num_starts}, {"kmax", "min(6, n / 10)"}}},
                        {"data_seed", "seed * 1000003 + size * 17 + case index"},
                        {"git_revision", revision}};
  for (const auto& c : cases) {
    run["cases"].push_back({{"name", c.name}, {"dims", c.dims}, {"student_t3", c.student_t}, {"weights", c.weights},
                            {"means", c.means}, {"scale", 1.0}});
  }
  fbm::WriteFileAtomically(out + "/run.json", run.dump(2) + "\n");
  std::printf("wrote %s/table.csv (%zu rows) and run.json\n", out.c_str(), results.size());
  return 0;
}
