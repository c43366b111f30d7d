// fbm gmm VALUES.csv: fit a mixture to one column of numbers, as the thresholds do.
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "experiments/fbm/commands.h"
#include "fbm/core/error.h"
#include "fbm/gmm/mixture_fit.h"
#include "fbm/gmm/threshold.h"
#include "fbm/io/file.h"
#include "fbm/io/values_csv.h"

namespace fbm::cli {

void AddGmmCommand(CLI::App& app) {
  struct Args {
    std::string file, selector = "bic", transform = "identity";
    int column = 1, kmax = 6;
    double s = 1.0;
    std::uint64_t seed = 1;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("gmm", "fit a Gaussian mixture to one column of a CSV file and show mu1 and o");
  cmd->add_option("VALUES", a->file, "CSV or plain text file of numbers (a header row is skipped)")->required();
  cmd->add_option("--column", a->column, "1-based column to fit")->capture_default_str()->check(CLI::Range(1, 1000000));
  cmd->add_option("--gmm", a->selector, "fj, bic, aic or fixed:K")->capture_default_str();
  cmd->add_option("--gmm-kmax", a->kmax, "largest number of components")->capture_default_str();
  cmd->add_option("--gmm-transform", a->transform, "identity or log")->capture_default_str();
  cmd->add_option("--s", a->s, "tuning parameter s of eq. (5)")->capture_default_str();
  cmd->add_option("--seed", a->seed, "seed")->capture_default_str();
  cmd->add_flag("--json", a->json, "print JSON");
  cmd->callback([a] {
    MixtureFitOptions o;
    if (!ParseMixtureSelector(a->selector, &o)) throw Error("--gmm: expected fj, bic, aic or fixed:K, got '" + a->selector + "'");
    o.kmax = a->kmax;
    o.em.seed = a->seed;
    if (a->transform == "log") {
      o.transform = MixtureTransform::kLog;
    } else if (a->transform != "identity") {
      throw Error("--gmm-transform: expected identity or log, got '" + a->transform + "'");
    }
    const MappedFile file(a->file);
    const ValuesColumn column = ParseValuesColumn(file.text(), a->file, a->column);
    std::vector<double> values;
    values.reserve(column.values.size());
    for (std::size_t i = 0; i < column.values.size(); ++i) {
      const double v = column.values[i];
      if (o.transform == MixtureTransform::kLog && v <= -1e-6) {
        throw Error(a->file + ": line " + std::to_string(column.lines[i]) + ": a negative value cannot be log-transformed");
      }
      values.push_back(o.transform == MixtureTransform::kLog ? std::log(v + 1e-6) : v);
    }
    const MixtureFit fit = FitMixture(o, values);
    const ThresholdResult t = ComputeThreshold(fit.mixture, a->s);
    nlohmann::json comps = nlohmann::json::array();
    for (const auto& c : fit.mixture.components) comps.push_back({{"weight", c.weight}, {"mean", c.mean}, {"sd", c.sd}});
    nlohmann::json path = nlohmann::json::array();
    for (std::size_t i = 0; i < fit.criterion.size(); ++i) path.push_back({{"k", fit.criterion_k[i]}, {"value", fit.criterion[i]}});
    const nlohmann::json j = {{"file", a->file}, {"values", fit.num_values}, {"selector", o.SelectorName()},
                              {"transform", o.TransformName()}, {"components", comps}, {"path", path},
                              {"mu1", t.mu1}, {"o", t.crossing}, {"s", a->s}, {"threshold", t.value},
                              {"note", t.note + (fit.message.empty() ? "" : (t.note.empty() ? "" : "; ") + fit.message)}};
    if (a->json) {
      std::cout << j.dump(2) << "\n";
      return;
    }
    std::printf("%s: %d values, %s, %s\n", a->file.c_str(), fit.num_values, o.SelectorName().c_str(), o.TransformName().c_str());
    std::printf("%zu components:\n", fit.mixture.components.size());
    for (const auto& c : fit.mixture.components) std::printf("  weight %.4f  mean %.6g  sd %.6g\n", c.weight, c.mean, c.sd);
    const std::string what = o.selector == MixtureSelector::kFigueiredoJain ? std::string("message length") : o.SelectorName();
    std::printf("%s path:", what.c_str());
    for (std::size_t i = 0; i < fit.criterion.size(); ++i) std::printf(" k=%d: %.2f", fit.criterion_k[i], fit.criterion[i]);
    std::printf("\nmu1 = %.6g, o(g1, g2) = %.6g, T(s = %g) = %.6g%s%s\n", t.mu1, t.crossing, a->s, t.value,
                j["note"].get<std::string>().empty() ? "" : "; ", j["note"].get<std::string>().c_str());
  });
}

}  // namespace fbm::cli
