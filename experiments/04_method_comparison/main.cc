// Experiment 04: the seed paper's method against `--method auto`, judged by the truth.
//
// Paired design: every method sees the same captures. The paper runs over a grid of s (the same
// s for both criteria) and is also reported at its best s per condition, chosen knowing the
// truth (the s of the highest mean ARI: an oracle no user has). Auto runs with its defaults,
// nothing tuned, and with each of its levers switched back to the paper's behaviour (ablation).
// The pairwise ranges and the TDCB order are computed once per capture and shared; the paper's
// mixtures are fitted once per capture and reused over the grid.
//
// Conditions (each `--seeds` captures, 60 s at 100 Hz unless said; "demo artefacts": 0.5 mm
// noise, 5 mm breathing, 10 mm/rad STA + 2 mm wobble, 2 % occlusion, as `fbm demo`):
//   human_rom     body human (43 Plug-in-Gait-like markers), ROM, demo artefacts;
//   human_dense   body human-dense (120 markers), ROM, demo artefacts;
//   dog_gait      body dog, gait, demo artefacts;
//   chain4x3      body chain, 4 segments x 3 markers, ROM, demo artefacts;
//   chain40x10    body chain, 40 x 10 (400 markers), ROM 30 s, demo artefacts;
//   poor_rom      human_rom with joint amplitudes x 0.4;
//   occlusion10   human_rom with 10 % occlusion;  occlusion20  with 20 %;
//   noise1        human_rom with 1 mm noise;
//   sta15         human_rom with 15 mm/rad STA;
//   gait_only     body human, gait (no ROM), demo artefacts;
//   swaps_ghosts  human_rom with 3 label swaps and 3 ghost markers;
//   human_rom_rotated, dog_gait_rotated
//                 the very captures of human_rom and dog_gait (same seeds), each turned by a
//                 random rotation and shifted up to 3 m: with the vertical from the floor rule
//                 (the default), orientation must cost nothing; orientation.csv pairs each
//                 rotated capture with its upright original, per method.
// Every body rests on a floor (synth/motion.h); every method uses the default vertical rule.
//
// Real recordings (`--real`): the labelled files of FBM_DATA_DIR whose marker set has a label map
// in experiments/04_method_comparison/label_maps (the truth from the labels' convention); the
// paper over the same s grid (and its best s per file, again an oracle) and auto, into real.csv.
//
//   fbm_exp04_method_comparison [--out DIR] [--seeds N] [--seed S] [--threads N] [--conditions ...]
//   fbm_exp04_method_comparison --real [--out DIR]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "experiments/common/experiment_support.h"
#include "fbm/core/internal/parallel.h"
#include "fbm/core/data_dir.h"
#include "fbm/core/error.h"
#include "fbm/io/capture_io.h"
#include "fbm/io/file.h"
#include "fbm/io/internal/json_text.h"
#include "fbm/io/label_map.h"
#include "fbm/structure/pipeline.h"
#include "fbm/structure/score.h"
#include "fbm/synth/synthesize.h"

namespace {

using fbm::experiments::BootstrapMeanInterval;
using fbm::experiments::Mean;
using fbm::experiments::TrialSeed;
using fbm::experiments::Wilson;

const std::vector<std::string> kConditions = {"human_rom", "human_dense", "dog_gait",    "chain4x3",
                                              "chain40x10", "poor_rom",   "occlusion10", "occlusion20",
                                              "noise1",    "sta15",       "gait_only",   "swaps_ghosts",
                                              "human_rom_rotated", "dog_gait_rotated"};
constexpr const char* kRotatedSuffix = "_rotated";

bool IsRotated(const std::string& c) {
  const std::string suffix = kRotatedSuffix;
  return c.size() > suffix.size() && c.compare(c.size() - suffix.size(), suffix.size(), suffix) == 0;
}
std::string BaseCondition(const std::string& c) {
  return IsRotated(c) ? c.substr(0, c.size() - std::string(kRotatedSuffix).size()) : c;
}
// A condition's captures are seeded by its base condition's place in kConditions, whichever
// conditions are run together: a rotated condition sees its base's captures.
std::uint64_t ConditionId(const std::string& c) {
  for (std::size_t k = 0; k < kConditions.size(); ++k) {
    if (kConditions[k] == BaseCondition(c)) return k;
  }
  throw fbm::Error("unknown condition '" + c + "'");
}
const std::vector<double> kSGrid = {-0.5, 0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0};

struct Variant {
  std::string name;
  fbm::FbmOptions options;
};

// auto with its defaults, then each lever switched (back to the paper's behaviour, or to the
// alternative that the defaults were chosen against).
std::vector<Variant> AutoVariants() {
  std::vector<Variant> v;
  fbm::FbmOptions base;
  base.method = fbm::FbmMethod::kAuto;
  v.push_back({"auto", base});
  auto with = [&](const std::string& name, auto change) {
    fbm::FbmOptions o = base;
    change(o.automatic);
    v.push_back({name, o});
  };
  // The soft-tissue term and the frame percentile of the rigid-part test, each side of its default.
  for (double mm : {4.0, 6.0, 10.0, 12.0}) {
    char name[48];
    std::snprintf(name, sizeof name, "auto-soft-tissue-%g", mm);
    with(name, [mm](fbm::AutoOptions& a) { a.parts.soft_tissue_mm = mm; });
  }
  for (double p : {50.0, 75.0, 95.0}) {
    char name[48];
    std::snprintf(name, sizeof name, "auto-frame-percentile-%g", p);
    with(name, [p](fbm::AutoOptions& a) { a.parts.frame_percentile = p; });
  }
  with("auto-soft-tissue-extreme-0", [](fbm::AutoOptions& a) { a.parts.soft_tissue_extreme_mm = 0; });
  for (double c : {2.0, 3.0}) {
    char name[48];
    std::snprintf(name, sizeof name, "auto-capture-soft-tissue-%g", c);
    with(name, [c](fbm::AutoOptions& a) { a.capture_soft_tissue_factor = c; });
  }
  with("auto-no-computed", [](fbm::AutoOptions& a) { a.computed_max_range_mm = 0; });
  return v;
}

fbm::synth::SynthOptions ConditionOptions(const std::string& condition, std::uint64_t seed) {
  const std::string c = BaseCondition(condition);
  fbm::synth::SynthOptions o;
  o.body = "human";
  o.motion.type = fbm::synth::MotionType::kRom;
  o.motion.seconds = 60;
  o.artefacts = fbm::synth::DemoArtefacts();
  o.seed = seed;
  if (c == "human_dense") o.body = "human-dense";
  if (c == "dog_gait") o.body = "dog", o.motion.type = fbm::synth::MotionType::kGait;
  if (c == "chain4x3") o.body = "chain", o.chain_segments = 4, o.chain_markers = 3;
  if (c == "chain40x10") o.body = "chain", o.chain_segments = 40, o.chain_markers = 10, o.motion.seconds = 30;
  if (c == "poor_rom") o.motion.amplitude_scale = 0.4;
  if (c == "occlusion10") o.artefacts.occluded_fraction = 0.10;
  if (c == "occlusion20") o.artefacts.occluded_fraction = 0.20;
  if (c == "noise1") o.artefacts.noise_mm = 1.0;
  if (c == "sta15") o.artefacts.sta_mm_per_rad = 15;
  if (c == "gait_only") o.motion.type = fbm::synth::MotionType::kGait;
  if (c == "swaps_ghosts") o.artefacts.swaps = 3, o.artefacts.ghosts = 3;
  return o;
}

struct Score {
  double ari = NAN, rooted = NAN, edge_f1 = NAN, groups = NAN;
  bool exact = false;
};

Score ScoreOf(const fbm::FbmModel& model, const fbm::ReferenceStructure& truth) {
  const fbm::StructureScore s = fbm::ScoreStructure(model, truth);
  return {s.partition.adjusted_rand_index, s.rooted_accuracy, s.edge_f1, static_cast<double>(model.groups.size()),
          s.partition.adjusted_rand_index > 1.0 - 1e-12 && s.links_correct == s.links && s.root_correct};
}

// (file under FBM_DATA_DIR, label map under label_maps/)
const std::vector<std::pair<std::string, std::string>> kRealFiles = {
    {"btkdata/PiG_Motion-FlatFoot-Full.c3d", "plug_in_gait.json"},
    {"c3d-org-samples/sample_01/Eb015pi.c3d", "segment_clusters_lower_body.json"},
    {"btkdata/mocap36.c3d", "skeleton_segment_names.json"}};

// Whether the data show each joint of the truth: per pair of adjacent segments, the R^E of the
// marker pairs across it (median, minimum) against the largest R^E within either segment. A
// joint whose cross pairs change their distance no more than the pairs within its segments is
// not shown by distances: no method reading R^E can separate those segments.
std::string JointEvidence(const std::string& file, const fbm::Capture& cap, const fbm::ReferenceStructure& truth,
                          const Eigen::MatrixXd& RE) {
  const int S = static_cast<int>(truth.segment_names.size());
  std::vector<std::vector<int>> members(S);
  for (int m = 0; m < cap.NumMarkers(); ++m) {
    const int k = truth.FindMarker(cap.labels[m]);
    if (k >= 0 && truth.marker_segment[k] >= 0) members[truth.marker_segment[k]].push_back(m);
  }
  auto within_max = [&](int seg) {
    double v = NAN;
    for (int a : members[seg]) {
      for (int b : members[seg]) {
        if (a < b && !std::isnan(RE(a, b))) v = std::isnan(v) ? RE(a, b) : std::max(v, RE(a, b));
      }
    }
    return v;
  };
  std::string out;
  for (int seg = 0; seg < S; ++seg) {
    const int p = truth.segment_parent[seg];
    if (p < 0 || members[seg].empty() || members[p].empty()) continue;
    std::vector<double> cross;
    for (int a : members[seg]) {
      for (int b : members[p]) {
        if (!std::isnan(RE(a, b))) cross.push_back(RE(a, b));
      }
    }
    if (cross.empty()) continue;
    std::sort(cross.begin(), cross.end());
    const double median = cross[cross.size() / 2], within = std::max(within_max(seg), within_max(p));
    char line[512];
    std::snprintf(line, sizeof line, "%s,%s,%s,%zu,%.2f,%.2f,%.2f,%d\n", file.c_str(), truth.segment_names[p].c_str(),
                  truth.segment_names[seg].c_str(), cross.size(), cross.front(), median, within,
                  std::isnan(within) ? -1 : (median > within ? 1 : 0));
    out += line;
  }
  return out;
}

int RunReal(const std::string& out, const std::string& revision) {
  std::string csv = "file,label_map,method,s,ari,rooted_accuracy,edge_f1,groups,segments,markers_scored,markers_unassigned\n";
  std::string evidence = "file,parent_segment,segment,cross_pairs,cross_min_mm,cross_median_mm,within_max_mm,shown\n";
  for (const auto& real_file : kRealFiles) {
    const std::string& file = real_file.first;  // named, not bound: lambdas below capture them
    const std::string& map = real_file.second;
    const std::string path = fbm::DataDir() + "/" + file;
    if (!std::filesystem::exists(path)) {
      std::printf("skipped %s: not found (set FBM_DATA_DIR)\n", path.c_str());
      continue;
    }
    const fbm::Capture cap = [&] {
      std::vector<std::string> dropped;
      return fbm::DropNeverSeenMarkers(fbm::ReadCapture(path), &dropped);
    }();
    const std::string map_path = std::string(FBM_SOURCE_DIR) + "/experiments/04_method_comparison/label_maps/" + map;
    const fbm::MappedFile mf(map_path);
    const fbm::ReferenceStructure truth =
        fbm::ReferenceFromLabelMap(fbm::internal::ParseJsonText(mf.text(), map_path), cap.labels, map_path);
    fbm::FbmOptions paper;
    fbm::FbmResult shared = fbm::InferFbm(paper, cap);
    evidence += JointEvidence(file, cap, truth, shared.ranges.distance_range);
    const fbm::PaperMixtures mixtures = fbm::FitPaperMixtures(paper, shared.ranges);
    auto add = [&](const std::string& method, double s) {
      const fbm::StructureScore sc = fbm::ScoreStructure(shared.model, truth);
      char line[512];
      std::snprintf(line, sizeof line, "%s,%s,%s,%s,%.4f,%.4f,%.4f,%zu,%d,%d,%d\n", file.c_str(), map.c_str(), method.c_str(),
                    std::isnan(s) ? "" : std::to_string(s).c_str(), sc.partition.adjusted_rand_index, sc.rooted_accuracy,
                    sc.edge_f1, shared.model.groups.size(), sc.num_segments, sc.markers_scored, sc.markers_unassigned);
      csv += line;
      std::printf("%-42s %-20s s %5s  ARI %.3f  rooted %.3f  F1 %.3f  groups %zu for %d segments\n", file.c_str(),
                  method.c_str(), std::isnan(s) ? "-" : std::to_string(s).substr(0, 4).c_str(), sc.partition.adjusted_rand_index,
                  sc.rooted_accuracy, sc.edge_f1, shared.model.groups.size(), sc.num_segments);
    };
    for (double s : kSGrid) {
      paper.s_distance = paper.s_coherence = s;
      fbm::InferFbmStructure(paper, cap, &mixtures, &shared);
      add("paper", s);
    }
    // auto with its defaults, and the clustering variants of the ablation.
    static const std::set<std::string> kRealVariants = {
        "auto", "auto-soft-tissue-extreme-0", "auto-capture-soft-tissue-2", "auto-no-computed"};
    for (const Variant& v : AutoVariants()) {
      if (!kRealVariants.count(v.name)) continue;
      fbm::InferFbmStructure(v.options, cap, nullptr, &shared);
      add(v.name, NAN);
    }
  }
  fbm::WriteFileAtomically(out + "/real.csv", csv);
  fbm::WriteFileAtomically(out + "/real_joint_evidence.csv", evidence);
  const nlohmann::json run = {{"experiment", "04_method_comparison --real"}, {"s_grid", kSGrid}, {"git_revision", revision}};
  fbm::WriteFileAtomically(out + "/real_run.json", run.dump(2) + "\n");
  std::printf("wrote %s/real.csv\n", out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"experiment 04: the paper's method against --method auto"};
  std::string out = "results/04_method_comparison";
  int seeds = 50, threads = 2;
  std::uint64_t seed = 1;
  std::vector<std::string> conditions = kConditions;
  app.add_option("--out", out)->capture_default_str();
  app.add_option("--seeds", seeds, "captures per condition")->capture_default_str();
  app.add_option("--conditions", conditions)->capture_default_str();
  app.add_option("--seed", seed)->capture_default_str();
  app.add_option("--threads", threads)->capture_default_str();
  std::vector<std::string> variant_names;
  app.add_option("--variants", variant_names, "the auto variants to run (default: all; auto itself always runs)");
  bool real = false;
  app.add_flag("--real", real, "score the labelled real recordings instead of the synthetic conditions");
  CLI11_PARSE(app, argc, argv);
  const std::string revision = fbm::experiments::GitRevision(FBM_SOURCE_DIR);
  std::filesystem::create_directories(out);
  if (real) return RunReal(out, revision);
  for (const auto& c : conditions) {
    try {
      ConditionId(c);
    } catch (const fbm::Error& e) {
      std::fprintf(stderr, "fbm_exp04_method_comparison: %s\n", e.what());
      return 2;
    }
  }

  std::vector<Variant> autos;
  for (Variant& v : AutoVariants()) {
    if (v.name == "auto" || variant_names.empty() ||
        std::find(variant_names.begin(), variant_names.end(), v.name) != variant_names.end())
      autos.push_back(std::move(v));
  }
  for (const auto& name : variant_names) {
    if (std::none_of(autos.begin(), autos.end(), [&](const Variant& v) { return v.name == name; })) {
      std::fprintf(stderr, "fbm_exp04_method_comparison: unknown variant '%s'\n", name.c_str());
      return 2;
    }
  }
  std::vector<std::string> methods;
  for (double s : kSGrid) {
    char name[32];
    std::snprintf(name, sizeof name, "paper-s%+.1f", s);
    methods.push_back(name);
  }
  for (const auto& v : autos) methods.push_back(v.name);
  const std::size_t np = kSGrid.size(), nm = methods.size();

  std::string per_capture = "condition,capture,seed,method,ari,exact,rooted_accuracy,edge_f1,groups\n";
  std::string table =
      "condition,method,captures,mean_ari,ari_ci_low,ari_ci_high,exact_recovery,exact_ci_low,exact_ci_high,"
      "mean_rooted_accuracy,rooted_ci_low,rooted_ci_high,mean_edge_f1,f1_ci_low,f1_ci_high,mean_groups,"
      "ari_minus_best_paper,diff_ci_low,diff_ci_high,f1_minus_best_paper,f1_diff_ci_low,f1_diff_ci_high\n";
  nlohmann::json best_s = nlohmann::json::object();
  std::map<std::string, std::vector<std::vector<Score>>> all_scores;
  for (std::size_t ci = 0; ci < conditions.size(); ++ci) {
    const std::string& condition = conditions[ci];
    const std::uint64_t id = ConditionId(condition);
    std::vector<std::vector<Score>> scores(static_cast<std::size_t>(seeds), std::vector<Score>(nm));
    fbm::internal::ParallelFor(
        static_cast<std::size_t>(seeds),
        [&](std::size_t b, std::size_t e) {
          for (std::size_t i = b; i < e; ++i) {
            fbm::synth::SynthResult syn = fbm::synth::Synthesize(ConditionOptions(condition, TrialSeed(seed, id, i)));
            if (IsRotated(condition)) {
              std::mt19937_64 rng(TrialSeed(seed, 2000 + id, i));
              std::normal_distribution<double> n;
              std::uniform_real_distribution<double> shift(-3000, 3000);
              const Eigen::Matrix3d R = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
              syn.capture.points = syn.capture.points.RigidlyMoved(R, Eigen::Vector3d(shift(rng), shift(rng), shift(rng)));
            }
            fbm::FbmOptions paper;
            paper.ranges.num_threads = 1;
            fbm::FbmResult shared = fbm::InferFbm(paper, syn.capture);  // ranges, TDCB, paper at s = 1
            fbm::PaperMixtures mixtures = fbm::FitPaperMixtures(paper, shared.ranges);
            for (std::size_t k = 0; k < np; ++k) {
              paper.s_distance = paper.s_coherence = kSGrid[k];
              fbm::InferFbmStructure(paper, syn.capture, &mixtures, &shared);
              scores[i][k] = ScoreOf(shared.model, syn.truth.structure);
            }
            for (std::size_t v = 0; v < autos.size(); ++v) {
              fbm::InferFbmStructure(autos[v].options, syn.capture, nullptr, &shared);
              scores[i][np + v] = ScoreOf(shared.model, syn.truth.structure);
            }
          }
        },
        1, static_cast<unsigned>(threads));
    // The oracle: the paper's s of the highest mean ARI on this condition.
    std::size_t best = 0;
    std::vector<double> mean_ari(nm);
    for (std::size_t k = 0; k < nm; ++k) {
      std::vector<double> a;
      for (const auto& s : scores) a.push_back(s[k].ari);
      mean_ari[k] = Mean(a);
      if (k < np && mean_ari[k] > mean_ari[best]) best = k;
    }
    best_s[condition] = kSGrid[best];
    for (std::size_t k = 0; k < nm; ++k) {
      std::vector<double> ari, rooted, f1, groups, dari, df1;
      int exact = 0;
      for (int i = 0; i < seeds; ++i) {
        const Score& x = scores[static_cast<std::size_t>(i)][k];
        const Score& p = scores[static_cast<std::size_t>(i)][best];
        ari.push_back(x.ari);
        rooted.push_back(x.rooted);
        f1.push_back(x.edge_f1);
        groups.push_back(x.groups);
        dari.push_back(x.ari - p.ari);
        df1.push_back(x.edge_f1 - p.edge_f1);
        exact += x.exact;
        char line[256];
        std::snprintf(line, sizeof line, "%s,%d,%llu,%s,%.6f,%d,%.6f,%.6f,%.0f\n", condition.c_str(), i,
                      static_cast<unsigned long long>(TrialSeed(seed, id, static_cast<std::uint64_t>(i))), methods[k].c_str(),
                      x.ari, x.exact ? 1 : 0, x.rooted, x.edge_f1, x.groups);
        per_capture += line;
      }
      const std::uint64_t bs = TrialSeed(seed, 1000 + ci, k);
      const auto [alo, ahi] = BootstrapMeanInterval(ari, bs);
      const auto [elo, ehi] = Wilson(exact, seeds);
      const auto [rlo, rhi] = BootstrapMeanInterval(rooted, bs + 1);
      const auto [flo, fhi] = BootstrapMeanInterval(f1, bs + 2);
      const auto [dlo, dhi] = BootstrapMeanInterval(dari, bs + 3);
      const auto [glo, ghi] = BootstrapMeanInterval(df1, bs + 4);
      char line[768];
      std::snprintf(line, sizeof line,
                    "%s,%s,%d,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.2f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n",
                    condition.c_str(), methods[k].c_str(), seeds, Mean(ari), alo, ahi, static_cast<double>(exact) / seeds, elo,
                    ehi, Mean(rooted), rlo, rhi, Mean(f1), flo, fhi, Mean(groups), Mean(dari), dlo, dhi, Mean(df1), glo, ghi);
      table += line;
      if (k == best || k >= np) {
        std::printf("%-12s %-22s%s ARI %.3f [%.3f, %.3f]  exact %.2f  rooted %.3f  F1 %.3f  groups %5.1f  dARI %+.3f [%+.3f, %+.3f]\n",
                    condition.c_str(), methods[k].c_str(), k == best ? "*" : " ", Mean(ari), alo, ahi,
                    static_cast<double>(exact) / seeds, Mean(rooted), Mean(f1), Mean(groups), Mean(dari), dlo, dhi);
      }
    }
    std::fflush(stdout);
    all_scores[condition] = std::move(scores);
  }
  // Orientation: each rotated capture against its upright original, per method.
  std::string orientation =
      "condition,method,captures,mean_ari_upright,mean_ari_rotated,ari_difference,diff_ci_low,diff_ci_high,"
      "mean_f1_upright,mean_f1_rotated,f1_difference,f1_diff_ci_low,f1_diff_ci_high,captures_scored_alike\n";
  for (const auto& [condition, rotated] : all_scores) {
    if (!IsRotated(condition) || !all_scores.count(BaseCondition(condition))) continue;
    const auto& upright = all_scores.at(BaseCondition(condition));
    for (std::size_t k = 0; k < nm; ++k) {
      std::vector<double> au, ar, fu, fr, da, df;
      int alike = 0;
      for (int i = 0; i < seeds; ++i) {
        const Score& u = upright[static_cast<std::size_t>(i)][k];
        const Score& r = rotated[static_cast<std::size_t>(i)][k];
        au.push_back(u.ari), ar.push_back(r.ari), fu.push_back(u.edge_f1), fr.push_back(r.edge_f1);
        da.push_back(r.ari - u.ari), df.push_back(r.edge_f1 - u.edge_f1);
        alike += r.ari == u.ari && r.edge_f1 == u.edge_f1 && r.rooted == u.rooted;
      }
      const std::uint64_t bs = TrialSeed(seed, 3000 + ConditionId(condition), k);
      const auto [dlo, dhi] = BootstrapMeanInterval(da, bs);
      const auto [flo, fhi] = BootstrapMeanInterval(df, bs + 1);
      char line[512];
      std::snprintf(line, sizeof line, "%s,%s,%d,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%d\n", condition.c_str(),
                    methods[k].c_str(), seeds, Mean(au), Mean(ar), Mean(da), dlo, dhi, Mean(fu), Mean(fr), Mean(df), flo, fhi,
                    alike);
      orientation += line;
      if (k >= np || k == 3) {
        std::printf("orientation %-18s %-22s ARI upright %.3f rotated %.3f  diff %+.4f [%+.4f, %+.4f]  alike %d/%d\n",
                    condition.c_str(), methods[k].c_str(), Mean(au), Mean(ar), Mean(da), dlo, dhi, alike, seeds);
      }
    }
  }
  if (orientation.find('\n') + 1 < orientation.size()) fbm::WriteFileAtomically(out + "/orientation.csv", orientation);
  fbm::WriteFileAtomically(out + "/table.csv", table);
  fbm::WriteFileAtomically(out + "/captures.csv", per_capture);
  nlohmann::json variants = nlohmann::json::object();
  for (const auto& v : autos) variants[v.name] = v.options.ToJson();
  const nlohmann::json run = {{"experiment", "04_method_comparison"}, {"seeds", seeds},       {"seed", seed},
                              {"conditions", conditions},           {"s_grid", kSGrid},     {"best_paper_s", best_s},
                              {"auto_variants", variants},          {"threads", threads},   {"git_revision", revision}};
  fbm::WriteFileAtomically(out + "/run.json", run.dump(2) + "\n");
  std::printf("wrote %s/table.csv, captures.csv and run.json\n", out.c_str());
  return 0;
}
