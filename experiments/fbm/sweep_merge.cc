#include "experiments/fbm/sweep_merge.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "experiments/fbm/sweep_spec.h"
#include "fbm/core/error.h"
#include "fbm/core/internal/seed_mix.h"
#include "fbm/io/file.h"
#include "fbm/io/internal/text.h"
#include "fbm/stats/confidence_intervals.h"
#include "fbm/stats/hypothesis_tests.h"
#include "fbm/stats/quantile.h"

namespace fbm::cli {
namespace {

namespace fs = std::filesystem;

const char* const kScores[] = {"ari", "nmi", "rooted_accuracy", "edge_f1", "exact", "groups"};
constexpr int kNumScores = 6;
constexpr int kExact = 4;

struct MergeArgs {
  std::string dir, out, pair_by, reference, paired;
  bool reference_given = false;
  int resamples = 2000;
};

// Per task: its scores (NaN where missing), whether it ran and whether it failed.
struct TaskRecord {
  bool present = false, failed = false;
  double score[kNumScores] = {NAN, NAN, NAN, NAN, NAN, NAN};
};

std::vector<TaskRecord> ReadTasks(const std::string& dir, const SweepSpec& spec, long* lines_read, long* duplicates) {
  std::vector<TaskRecord> tasks(static_cast<std::size_t>(spec.NumTasks()));
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("tasks-", 0) == 0 && name.size() > 6 && e.path().extension() == ".jsonl") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw Error(dir + ": no tasks-*.jsonl (run fbm sweep SPEC --out " + dir + " first)");
  for (const std::string& path : files) {
    const MappedFile f(path);
    const std::string_view text = f.text();
    if (!text.empty() && text.back() != '\n') std::fprintf(stderr, "fbm: note: %s: the torn last line is ignored\n", path.c_str());
    ForEachTaskLine(text, path, spec.NumTasks(), dir + "/spec.json", [&](const std::string& where, long id, const nlohmann::json& j) {
      ++*lines_read;
      TaskRecord& t = tasks[static_cast<std::size_t>(id)];
      if (t.present) {
        ++*duplicates;
        return;
      }
      t.present = true;
      if (j.contains("error") || !j.contains("scores") || !j["scores"].is_object()) {
        t.failed = true;
        return;
      }
      const auto& s = j["scores"];
      for (int k = 0; k < kNumScores; ++k) {
        if (!s.contains(kScores[k])) throw Error(where + ": no score '" + std::string(kScores[k]) + "'");
        const auto& v = s[kScores[k]];
        if (v.is_boolean()) {
          t.score[k] = v.get<bool>() ? 1.0 : 0.0;
        } else if (v.is_number()) {
          t.score[k] = v.get<double>();
        } else if (!v.is_null()) {
          throw Error(where + ": score '" + std::string(kScores[k]) + "' is not a number");
        }
      }
    });
  }
  return tasks;
}

std::string Number(double v) {
  if (!std::isfinite(v)) return std::isnan(v) ? "" : (v > 0 ? "inf" : "-inf");
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string ValueText(const nlohmann::ordered_json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

// The bootstrap seed of a score in a table: the same for every cell, so that the table does not
// depend on how the sweep ran and cells with equal values get equal intervals.
std::uint64_t BootstrapSeed(int score, int table) {
  return internal::MixSeed(static_cast<std::uint64_t>(score) * 0xBF58476D1CE4E5B9ULL +
                           static_cast<std::uint64_t>(table) * 0x94D049BB133111EBULL + 1);
}

// Mean, median and 95 % interval of one score's values.
struct Summary {
  double mean = NAN, median = NAN, low = NAN, high = NAN;
};
Summary Summarise(const std::vector<double>& v, bool proportion, std::uint64_t seed, int resamples) {
  Summary s;
  if (v.empty()) return s;
  s.mean = FiniteMean(v);
  std::vector<double> copy = v;
  s.median = Percentile(copy, 50.0);
  if (proportion) {
    int k = 0;
    for (double x : v) k += x > 0.5;
    const Interval i = WilsonInterval(k, static_cast<int>(v.size()));
    s.low = i.low, s.high = i.high;
  } else {
    const Interval i = BcaInterval(v, BootstrapReplicates(v, resamples, seed)).interval;
    s.low = i.low, s.high = i.high;
  }
  return s;
}

struct Cell {
  long synth = 0, infer = 0;
};

long TaskId(const SweepSpec& spec, const Cell& c, std::size_t seed) {
  return (c.synth * static_cast<long>(spec.seeds.size()) + static_cast<long>(seed)) * spec.num_infer_combinations + c.infer;
}

void Merge(const MergeArgs& a) {
  const std::string spec_path = a.dir + "/spec.json";
  if (!fs::is_directory(a.dir)) throw Error(a.dir + ": not a folder");
  const SweepSpec spec = ReadSweepSpec(spec_path);
  CheckOutputPath(a.out, {spec_path});
  int pair_axis = -1, reference_level = 0;
  std::string paired = a.paired;
  if (!a.pair_by.empty()) {
    for (int k = 0; k < static_cast<int>(spec.axes.size()); ++k) {
      if (spec.axes[k].name == a.pair_by) pair_axis = k;
    }
    if (pair_axis < 0) throw Error("--pair-by: '" + a.pair_by + "' is not an axis of " + spec_path);
    if (spec.axes[pair_axis].values.size() < 2) throw Error("--pair-by: axis '" + a.pair_by + "' has one value");
    if (a.reference_given) {
      reference_level = -1;
      for (int v = 0; v < static_cast<int>(spec.axes[pair_axis].values.size()); ++v) {
        if (ValueText(spec.axes[pair_axis].values[v]) == a.reference) reference_level = v;
      }
      if (reference_level < 0) throw Error("--reference: '" + a.reference + "' is not a value of axis '" + a.pair_by + "'");
    }
    if (paired.empty()) {
      paired = a.out.size() > 4 && a.out.substr(a.out.size() - 4) == ".csv" ? a.out.substr(0, a.out.size() - 4) : a.out;
      paired += "_paired.csv";
    }
    CheckOutputPath(paired, {spec_path, a.out});
  }
  long lines = 0, duplicates = 0;
  const std::vector<TaskRecord> tasks = ReadTasks(a.dir, spec, &lines, &duplicates);
  const auto task_of = [&](long id) { return TaskOf(spec, id); };

  // The table of cells.
  std::string table;
  for (const auto& axis : spec.axes) table += internal::CsvField(axis.name) + ",";
  table += "n,missing,errors";
  for (const char* s : kScores) table += std::string(",") + s + "_mean," + s + "_median," + s + "_ci_low," + s + "_ci_high";
  table += "\n";
  long cells = 0, missing_total = 0, errors_total = 0;
  for (long sc = 0; sc < spec.num_synth_combinations; ++sc) {
    for (long ic = 0; ic < spec.num_infer_combinations; ++ic) {
      const Cell cell{sc, ic};
      const SweepTask any = task_of(TaskId(spec, cell, 0));
      std::vector<double> values[kNumScores];
      long missing = 0, errors = 0;
      for (std::size_t s = 0; s < spec.seeds.size(); ++s) {
        const TaskRecord& t = tasks[static_cast<std::size_t>(TaskId(spec, cell, s))];
        if (!t.present) {
          ++missing;
        } else if (t.failed) {
          ++errors;
        } else {
          for (int k = 0; k < kNumScores; ++k) {
            if (!std::isnan(t.score[k])) values[k].push_back(t.score[k]);
          }
        }
      }
      ++cells;
      missing_total += missing;
      errors_total += errors;
      for (std::size_t k = 0; k < spec.axes.size(); ++k) table += internal::CsvField(ValueText(spec.axes[k].values[any.level[k]])) + ",";
      table += std::to_string(values[0].size()) + "," + std::to_string(missing) + "," + std::to_string(errors);
      for (int k = 0; k < kNumScores; ++k) {
        const Summary s = Summarise(values[k], k == kExact, BootstrapSeed(k, 0), a.resamples);
        table += "," + Number(s.mean) + "," + Number(s.median) + "," + Number(s.low) + "," + Number(s.high);
      }
      table += "\n";
    }
  }

  // The paired table.
  std::string paired_table;
  long comparisons = 0;
  if (pair_axis >= 0) {
    struct Row {
      std::string prefix;
      int score;
      int n;
      Summary diff;
      SignedRankResult test;
    };
    std::vector<Row> rows;
    const SweepAxis& axis = spec.axes[pair_axis];
    // Each cell at the reference value, against each other value with the other axes fixed.
    for (long sc = 0; sc < spec.num_synth_combinations; ++sc) {
      for (long ic = 0; ic < spec.num_infer_combinations; ++ic) {
        const Cell ref{sc, ic};
        const SweepTask rt = task_of(TaskId(spec, ref, 0));
        if (rt.level[pair_axis] != reference_level) continue;
        for (int v = 0; v < static_cast<int>(axis.values.size()); ++v) {
          if (v == reference_level) continue;
          // The cell with axis value v: the same levels but one.
          SweepTask other = rt;
          other.level[pair_axis] = v;
          long osc = 0, oic = 0;
          for (int k : spec.synth_axes) osc = osc * static_cast<long>(spec.axes[k].values.size()) + other.level[k];
          for (int k : spec.infer_axes) oic = oic * static_cast<long>(spec.axes[k].values.size()) + other.level[k];
          const Cell oc{osc, oic};
          std::string prefix;
          for (std::size_t k = 0; k < spec.axes.size(); ++k) prefix += internal::CsvField(ValueText(spec.axes[k].values[other.level[k]])) + ",";
          prefix += internal::CsvField(ValueText(axis.values[reference_level])) + ",";
          for (int k = 0; k < kNumScores; ++k) {
            std::vector<double> d;
            for (std::size_t s = 0; s < spec.seeds.size(); ++s) {
              const TaskRecord& x = tasks[static_cast<std::size_t>(TaskId(spec, oc, s))];
              const TaskRecord& y = tasks[static_cast<std::size_t>(TaskId(spec, ref, s))];
              if (x.present && y.present && !x.failed && !y.failed && !std::isnan(x.score[k]) && !std::isnan(y.score[k])) {
                d.push_back(x.score[k] - y.score[k]);
              }
            }
            Row row{prefix, k, static_cast<int>(d.size()),
                    Summarise(d, false, BootstrapSeed(k, 1), a.resamples),
                    WilcoxonSignedRank(d)};
            if (d.empty()) row.test.p_value = NAN;
            rows.push_back(std::move(row));
          }
        }
      }
    }
    // Holm over the rows of each score.
    std::vector<double> holm(rows.size(), NAN);
    for (int k = 0; k < kNumScores; ++k) {
      std::vector<double> p;
      std::vector<std::size_t> at;
      for (std::size_t r = 0; r < rows.size(); ++r) {
        if (rows[r].score == k) p.push_back(rows[r].test.p_value), at.push_back(r);
      }
      const std::vector<double> adj = HolmAdjust(p);
      for (std::size_t i = 0; i < at.size(); ++i) holm[at[i]] = adj[i];
    }
    for (const auto& x : spec.axes) paired_table += internal::CsvField(x.name) + ",";
    paired_table += "reference,score,n_pairs,mean_difference,ci_low,ci_high,median_difference,wilcoxon_statistic,nonzero,p_value,exact_p,p_holm\n";
    for (std::size_t r = 0; r < rows.size(); ++r) {
      const Row& row = rows[r];
      paired_table += row.prefix + kScores[row.score] + "," + std::to_string(row.n) + "," + Number(row.diff.mean) + "," +
                      Number(row.diff.low) + "," + Number(row.diff.high) + "," + Number(row.diff.median) + "," +
                      Number(row.test.statistic) + "," + std::to_string(row.test.n) + "," + Number(row.test.p_value) + "," +
                      (row.test.exact ? "true" : "false") + "," + Number(holm[r]) + "\n";
    }
    comparisons = static_cast<long>(rows.size()) / kNumScores;
  }
  WriteFileAtomically(a.out, table);
  if (!paired.empty()) WriteFileAtomically(paired, paired_table);
  std::printf("%s: %ld cells of %zu seeds from %ld lines (%ld duplicates), %ld tasks missing, %ld failed\n", a.out.c_str(), cells,
              spec.seeds.size(), lines, duplicates, missing_total, errors_total);
  if (!paired.empty()) {
    std::printf("%s: %ld comparisons with %s = %s, %d scores each\n", paired.c_str(), comparisons, a.pair_by.c_str(),
                ValueText(spec.axes[pair_axis].values[reference_level]).c_str(), kNumScores);
  }
}

}  // namespace

CLI::App* AddSweepMergeCommand(CLI::App* sweep) {
  auto a = std::make_shared<MergeArgs>();
  CLI::App* cmd = sweep->add_subcommand("merge", "merge a sweep's lines into a table per cell, and paired comparisons");
  cmd->add_option("DIR", a->dir, "the sweep's --out folder")->required();
  cmd->add_option("-o,--output", a->out, "the table (CSV)")->required();
  cmd->add_option("--pair-by", a->pair_by, "compare the values of this axis with its reference, paired by seed");
  auto* reference = cmd->add_option("--reference", a->reference, "the reference value of --pair-by (default: its first)");
  cmd->add_option("--paired", a->paired, "the paired table (default: OUTPUT with _paired.csv)");
  cmd->add_option("--resamples", a->resamples, "bootstrap resamples")->capture_default_str()->check(CLI::Range(100, 1000000));
  cmd->callback([a, reference] {
    a->reference_given = reference->count() > 0;
    if (a->reference_given && a->pair_by.empty()) throw Error("--reference needs --pair-by");
    Merge(*a);
  });
  return cmd;
}

}  // namespace fbm::cli
