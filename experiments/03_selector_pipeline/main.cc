// Experiment 03: which mixture selector gives the best structures? The thresholds of eq. (5)
// come from mixtures fitted to the pairwise ranges; this runs the whole inference (default
// options but the selector) on synthetic captures with ground truth and scores the result.
// Paired design: every selector sees the same captures, and differences to BIC are reported with
// bootstrap intervals of the paired differences.
//
// Conditions (each `--seeds` captures):
//   chain4x3       rigid chain, 4 segments x 3 markers, 45 deg joints, 0.3 mm noise, 20 s;
//   chain6x4       rigid chain, 6 x 4 markers, 30 deg, 0.5 mm noise, 20 s;
//   human_rom      body human, ROM 60 s, the demo's artefacts (0.5 mm noise, 5 mm breathing,
//                  10 mm/rad STA + 2 mm wobble, 2 % occlusion);
//   human_dense    the same on body human-dense (120 markers);
//   dog_gait       body dog, gait 60 s, the same artefacts.
// Selectors: bic (the default), aic, fj (FJ with eq. 17), fj-code (FJ with mixtures4.m's length).
//
//   fbm_exp03_selector_pipeline [--out DIR] [--seeds N] [--seed S] [--threads N]
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "experiments/common/experiment_support.h"
#include "fbm/core/internal/parallel.h"
#include "fbm/io/file.h"
#include "fbm/structure/pipeline.h"
#include "fbm/structure/score.h"
#include "fbm/synth/rigid_chain.h"
#include "fbm/synth/synthesize.h"

namespace {

using fbm::experiments::BootstrapMeanInterval;
using fbm::experiments::Mean;
using fbm::experiments::TrialSeed;
using fbm::experiments::Wilson;

const std::vector<std::string> kConditions = {"chain4x3", "chain6x4", "human_rom", "human_dense", "dog_gait"};
const std::vector<std::string> kSelectors = {"bic", "aic", "fj", "fj-code"};

struct Capture {
  fbm::Capture capture;
  fbm::ReferenceStructure truth;
};

Capture Make(const std::string& condition, std::uint64_t seed) {
  Capture c;
  if (condition.rfind("chain", 0) == 0) {
    fbm::synth::RigidChainOptions o;
    const bool small = condition == "chain4x3";
    o.num_segments = small ? 4 : 6;
    o.markers_per_segment = small ? 3 : 4;
    o.amplitude_deg = small ? 45 : 30;
    o.noise_mm = small ? 0.3 : 0.5;
    o.seconds = 20;
    o.seed = seed;
    fbm::synth::RigidChainTruth t;
    c.capture = fbm::synth::GenerateRigidChain(o, &t);
    c.truth.marker_labels = c.capture.labels;
    c.truth.marker_segment = t.marker_segment;
    c.truth.segment_parent = t.segment_parent;
    for (int s = 0; s < o.num_segments; ++s) c.truth.segment_names.push_back("S" + std::to_string(s));
    c.truth.root_segment = 0;
    return c;
  }
  fbm::synth::SynthOptions o;
  o.body = condition == "human_dense" ? "human-dense" : condition == "dog_gait" ? "dog" : "human";
  o.motion.type = condition == "dog_gait" ? fbm::synth::MotionType::kGait : fbm::synth::MotionType::kRom;
  o.motion.seconds = 60;
  o.artefacts = fbm::synth::DemoArtefacts();
  o.seed = seed;
  fbm::synth::SynthResult r = fbm::synth::Synthesize(o);
  c.capture = std::move(r.capture);
  c.truth = r.truth.structure;
  return c;
}

struct Score {
  double ari = NAN, rooted = NAN;
  bool exact = false;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"experiment 03: mixture selectors judged by the structures they give"};
  std::string out = "results/03_selector_pipeline";
  int seeds = 20, threads = 2;
  std::uint64_t seed = 1;
  std::vector<std::string> conditions = kConditions;
  app.add_option("--out", out)->capture_default_str();
  app.add_option("--seeds", seeds, "captures per condition")->capture_default_str();
  app.add_option("--conditions", conditions)->capture_default_str();
  app.add_option("--seed", seed)->capture_default_str();
  app.add_option("--threads", threads)->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  const std::string revision = fbm::experiments::GitRevision(FBM_SOURCE_DIR);  // of the code that runs
  std::filesystem::create_directories(out);

  std::string csv =
      "condition,selector,captures,exact_recovery,exact_ci_low,exact_ci_high,mean_ari,ari_ci_low,ari_ci_high,"
      "mean_rooted_accuracy,rooted_ci_low,rooted_ci_high,mean_ari_minus_bic,diff_ci_low,diff_ci_high,mean_groups\n";
  for (std::size_t ci = 0; ci < conditions.size(); ++ci) {
    const std::string& condition = conditions[ci];
    // scores[capture][selector]
    std::vector<std::vector<Score>> scores(static_cast<std::size_t>(seeds), std::vector<Score>(kSelectors.size()));
    std::vector<std::vector<double>> groups(kSelectors.size(), std::vector<double>(static_cast<std::size_t>(seeds), NAN));
    fbm::internal::ParallelFor(static_cast<std::size_t>(seeds), [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) {
        const Capture c = Make(condition, TrialSeed(seed, ci, i));
        for (std::size_t si = 0; si < kSelectors.size(); ++si) {
          fbm::FbmOptions o;
          o.ranges.num_threads = 1;
          if (!fbm::ParseMixtureSelector(kSelectors[si], &o.gmm)) return;
          const fbm::FbmResult r = fbm::InferFbm(o, c.capture);
          const fbm::StructureScore s = fbm::ScoreStructure(r.model, c.truth);
          scores[i][si] = {s.partition.adjusted_rand_index, s.rooted_accuracy,
                           s.partition.adjusted_rand_index > 1.0 - 1e-12 && s.links_correct == s.links && s.root_correct};
          groups[si][i] = static_cast<double>(r.model.groups.size());
        }
      }
    }, 1, static_cast<unsigned>(threads));
    for (std::size_t si = 0; si < kSelectors.size(); ++si) {
      std::vector<double> ari, rooted, diff;
      int exact = 0;
      for (int i = 0; i < seeds; ++i) {
        const Score& x = scores[static_cast<std::size_t>(i)][si];
        ari.push_back(x.ari);
        rooted.push_back(x.rooted);
        diff.push_back(x.ari - scores[static_cast<std::size_t>(i)][0].ari);
        exact += x.exact;
      }
      const auto [elo, ehi] = Wilson(exact, seeds);
      const auto [alo, ahi] = BootstrapMeanInterval(ari, TrialSeed(seed, 1000 + ci, si));
      const auto [rlo, rhi] = BootstrapMeanInterval(rooted, TrialSeed(seed, 2000 + ci, si));
      const auto [dlo, dhi] = BootstrapMeanInterval(diff, TrialSeed(seed, 3000 + ci, si));
      char line[512];
      std::snprintf(line, sizeof line, "%s,%s,%d,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.2f\n",
                    condition.c_str(), kSelectors[si].c_str(), seeds, static_cast<double>(exact) / seeds, elo, ehi, Mean(ari),
                    alo, ahi, Mean(rooted), rlo, rhi, Mean(diff), dlo, dhi, Mean(groups[si]));
      csv += line;
      std::printf("%-12s %-8s exact %.2f [%.2f, %.2f]  ARI %.3f [%.3f, %.3f]  rooted %.3f  dARI vs bic %+.3f [%+.3f, %+.3f]  groups %.1f\n",
                  condition.c_str(), kSelectors[si].c_str(), static_cast<double>(exact) / seeds, elo, ehi, Mean(ari), alo, ahi,
                  Mean(rooted), Mean(diff), dlo, dhi, Mean(groups[si]));
      std::fflush(stdout);
    }
  }
  fbm::WriteFileAtomically(out + "/table.csv", csv);
  const nlohmann::json run = {{"experiment", "03_selector_pipeline"},
                              {"seeds", seeds},
                              {"seed", seed},
                              {"conditions", conditions},
                              {"selectors", kSelectors},
                              {"threads", threads},
                              {"git_revision", revision}};
  fbm::WriteFileAtomically(out + "/run.json", run.dump(2) + "\n");
  std::printf("wrote %s/table.csv and run.json\n", out.c_str());
  return 0;
}
