// fbm sweep SPEC --out DIR: every task of a sweep spec (experiments/fbm/sweep_spec.h), one JSON
// line each in DIR/tasks-I-of-N.jsonl; fbm sweep merge DIR: the table (sweep_merge.h).
//
// A task is exactly `fbm synth <synth arguments> -o D`, `fbm infer D/<name>.c3d <infer
// arguments>`, `fbm score`: the capture is synthesized, encoded as the C3D `fbm synth` writes and
// read back, so a line can be reproduced with the command line (its synth_args and infer_args).
// Tasks of one capture share it and, where the options that shape them agree, the pairwise
// ranges and the TDCB order.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <thread>

#include <unistd.h>

#include "experiments/fbm/commands.h"
#include "experiments/fbm/infer_options.h"
#include "experiments/fbm/progress.h"
#include "experiments/fbm/sweep_merge.h"
#include "experiments/fbm/sweep_spec.h"
#include "fbm/core/error.h"
#include "fbm/io/c3d_writer.h"
#include "fbm/io/capture_io.h"
#include "fbm/io/file.h"
#include "fbm/structure/pipeline.h"
#include "fbm/structure/score.h"
#include "fbm/synth/synthesize.h"
#include "fbm_revision.h"

namespace fbm::cli {
namespace {

using ordered_json = nlohmann::ordered_json;
namespace fs = std::filesystem;

struct SweepArgs {
  std::string spec, out, shard = "1/1";
  int jobs = 1;
  bool resume = false;
};

// "I/N" with 1 <= I <= N.
std::pair<long, long> ParseShard(const std::string& s) {
  long i = 0, n = 0;
  char tail = 0;
  if (std::sscanf(s.c_str(), "%ld/%ld%c", &i, &n, &tail) != 2 || n < 1 || i < 1 || i > n || n > 1'000'000) {
    throw Error("--shard: expected I/N with 1 <= I <= N, got '" + s + "'");
  }
  return {i, n};
}

// The options that shape the pairwise ranges and the TDCB order: tasks that agree on them share
// those of their capture.
std::string SharedKey(const FbmOptions& o) {
  nlohmann::json j = o.ToJson();
  for (const char* k : {"method", "gmm", "gmm_kmax", "gmm_min_values_per_component", "gmm_transform", "em", "fj_tolerance",
                        "s_distance", "s_coherence", "auto"}) {
    j.erase(k);
  }
  return j.dump() + std::to_string(o.tdcb.up_direction.has_value());
}

// The options the paper's mixtures depend on besides the ranges.
std::string MixtureKey(const FbmOptions& o) {
  const nlohmann::json j = o.ToJson();
  nlohmann::json k;
  for (const char* key : {"gmm", "gmm_kmax", "gmm_min_values_per_component", "gmm_transform", "em", "fj_tolerance"}) k[key] = j[key];
  return k.dump();
}

ordered_json Scores(const StructureScore& s, const FbmModel& m) {
  ordered_json j;
  j["ari"] = s.partition.adjusted_rand_index;
  j["nmi"] = s.partition.normalized_mutual_information;
  j["vi"] = s.partition.variation_of_information;
  j["rooted_accuracy"] = s.rooted_accuracy;
  j["edge_precision"] = s.edge_precision;
  j["edge_recall"] = s.edge_recall;
  j["edge_f1"] = s.edge_f1;
  j["exact"] = s.partition.adjusted_rand_index > 1.0 - 1e-12 && s.links_correct == s.links && s.root_correct;
  j["root_correct"] = s.root_correct;
  j["groups"] = static_cast<int>(m.groups.size());
  j["segments"] = s.num_segments;
  j["unassigned"] = s.markers_unassigned;
  return j;
}

// Reads the lines already in `path` (for --resume): the ids of the tasks done. A last line
// without its newline was torn by a kill: it is cut off the file.
std::vector<char> DoneTasks(const std::string& path, long num_tasks) {
  std::vector<char> done(static_cast<std::size_t>(num_tasks), 0);
  if (!fs::exists(path)) return done;
  std::string text;
  {
    const MappedFile f(path);
    text = std::string(f.text());
  }
  const std::size_t end = text.rfind('\n');
  const std::size_t keep = end == std::string::npos ? 0 : end + 1;
  if (keep < text.size()) {
    std::error_code ec;
    fs::resize_file(path, keep, ec);
    if (ec) throw Error(path + ": cannot cut the torn last line: " + ec.message());
    std::fprintf(stderr, "fbm: note: %s: a torn last line (%zu bytes) was cut off\n", path.c_str(), text.size() - keep);
  }
  ForEachTaskLine(std::string_view(text).substr(0, keep), path, num_tasks, "the spec",
                  [&](const std::string&, long id, const nlohmann::json&) { done[static_cast<std::size_t>(id)] = 1; });
  return done;
}

class Sweep {
 public:
  Sweep(const SweepSpec& spec, const std::string& path, int infer_threads)
      : spec_(spec), path_(path), infer_threads_(infer_threads) {}

  void Open() {
    file_ = std::fopen(path_.c_str(), "ab");
    if (file_ == nullptr) throw Error(path_ + ": cannot open for appending");
  }
  ~Sweep() {
    if (file_ != nullptr) std::fclose(file_);
  }

  // The tasks of capture c that are not done, one line each.
  void RunCapture(long c, const std::vector<long>& tasks, Progress* progress) {
    const SweepTask first = TaskOf(spec_, tasks.front());
    const auto t0 = std::chrono::steady_clock::now();
    std::string synth_error;
    Capture cap;
    synth::SynthResult sr;
    try {
      const synth::SynthOptions o = SynthOptionsOf(spec_, first);
      sr = synth::Synthesize(o);
      const std::string bytes = EncodeC3d(sr.capture);
      const std::string name = sr.capture.source.path + ".c3d";
      cap = ParseCapture(std::span(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()), name, FileFormat::kC3d, {});
      std::vector<std::string> dropped;
      cap = DropNeverSeenMarkers(std::move(cap), &dropped);
    } catch (const Error& e) {
      synth_error = e.what();
    }
    const double synth_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::map<std::string, FbmResult> shared;
    std::map<std::string, PaperMixtures> mixtures;
    for (long id : tasks) {
      const SweepTask t = TaskOf(spec_, id);
      ordered_json line;
      line["task"] = id;
      line["capture"] = c;
      line["seed"] = t.seed;
      line["inputs"] = TaskInputs(spec_, t);
      line["synth_args"] = SynthArguments(spec_, t);
      line["infer_args"] = InferArguments(spec_, t);
      const auto t1 = std::chrono::steady_clock::now();
      bool reused = false;
      if (!synth_error.empty()) {
        line["error"] = synth_error;
      } else {
        try {
          InferArgs args = InferArgsOf(spec_, t);
          if (args.threads == 0) args.threads = infer_threads_;
          FbmOptions o = InferOptionsFromArgs(args);
          ApplyCaptureInferOptions(args, cap, cap.source.path, &o);
          o.keep_coherence_range = true;  // the ranges are shared by tasks of either method
          const std::string key = SharedKey(o);
          FbmResult r;
          const auto it = shared.find(key);
          if (it == shared.end()) {
            r = InferFbm(o, cap);
            shared.emplace(key, r);
          } else {
            r = it->second;
            reused = true;
            // The paper's mixtures depend on the ranges and the mixture options only, not on s.
            const PaperMixtures* m = nullptr;
            if (o.method == FbmMethod::kPaper) {
              const std::string mkey = key + MixtureKey(o);
              auto mit = mixtures.find(mkey);
              if (mit == mixtures.end()) mit = mixtures.emplace(mkey, FitPaperMixtures(o, r.ranges)).first;
              m = &mit->second;
            }
            InferFbmStructure(o, cap, m, &r);
          }
          const StructureScore s = ScoreStructure(r.model, sr.truth.structure);
          line["scores"] = Scores(s, r.model);
          line["thresholds"] = {{"distance", r.model.distance_threshold.value},
                                {"coherence", r.model.coherence_threshold.value}};
        } catch (const Error& e) {
          line["error"] = e.what();
        }
      }
      const double infer_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
      line["fbm_version"] = FBM_VERSION;
      line["revision"] = FBM_REVISION;
      line["timings"] = {{"synth_s", synth_s}, {"infer_s", infer_s}, {"ranges_reused", reused}};
      Write(line.dump() + "\n", !line.contains("error"));
      progress->Advance();
    }
  }

  long written() const { return written_; }
  long errors() const { return errors_; }

 private:
  void Write(const std::string& text, bool ok) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (std::fwrite(text.data(), 1, text.size(), file_) != text.size() || std::fflush(file_) != 0) {
      throw Error(path_ + ": cannot write");
    }
    ++written_;
    errors_ += !ok;
  }

  const SweepSpec& spec_;
  std::string path_;
  int infer_threads_;
  std::FILE* file_ = nullptr;
  std::mutex mutex_;
  long written_ = 0, errors_ = 0;
};

void RunSweep(const SweepArgs& a) {
  const SweepSpec spec = ReadSweepSpec(a.spec);
  const auto [shard, shards] = ParseShard(a.shard);
  if (a.jobs < 1 || a.jobs > 256) throw Error("--jobs: expected 1 to 256, got " + std::to_string(a.jobs));
  std::error_code ec;
  fs::create_directories(a.out, ec);
  if (!fs::is_directory(a.out)) throw Error(a.out + ": cannot create the output folder" + (ec ? ": " + ec.message() : ""));
  // The spec beside the lines: every shard of a sweep must run the same one.
  const std::string spec_copy = a.out + "/spec.json", text = spec.json.dump(2) + "\n";
  if (fs::exists(spec_copy)) {
    const MappedFile f(spec_copy);
    if (f.text() != text) throw Error(spec_copy + " holds another spec than " + a.spec + ": give another --out");
  } else {
    WriteFileAtomically(spec_copy, text);
  }
  const std::string path = a.out + "/tasks-" + std::to_string(shard) + "-of-" + std::to_string(shards) + ".jsonl";
  if (!a.resume && fs::exists(path) && fs::file_size(path) > 0) {
    throw Error(path + " exists: --resume continues it, or remove it");
  }
  const std::vector<char> done = DoneTasks(path, spec.NumTasks());
  // The captures of this shard (capture c in shard c mod N), with their tasks not done.
  std::vector<std::pair<long, std::vector<long>>> work;
  long shard_tasks = 0, already = 0;
  const long per_capture = spec.num_infer_combinations;
  for (long c = shard - 1; c < spec.NumCaptures(); c += shards) {
    std::vector<long> tasks;
    for (long id = c * per_capture; id < (c + 1) * per_capture; ++id) {
      ++shard_tasks;
      if (done[static_cast<std::size_t>(id)]) {
        ++already;
      } else {
        tasks.push_back(id);
      }
    }
    if (!tasks.empty()) work.emplace_back(c, std::move(tasks));
  }
  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  Sweep sweep(spec, path, std::max(1, cores / a.jobs));
  sweep.Open();
  Progress progress("fbm sweep", shard_tasks, "tasks", already);
  std::atomic<std::size_t> next{0};
  std::mutex failure_mutex;
  std::exception_ptr failure;
  auto worker = [&] {
    for (;;) {
      {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (failure) return;
      }
      const std::size_t k = next++;
      if (k >= work.size()) return;
      try {
        sweep.RunCapture(work[k].first, work[k].second, &progress);
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        return;
      }
    }
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < std::min<int>(a.jobs, static_cast<int>(work.size())); ++j) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  progress.Finish();
  if (failure) std::rethrow_exception(failure);
  std::printf("%s: %ld tasks of %ld in shard %ld/%ld (%ld already there), %ld with an error; merge with: fbm sweep merge %s -o table.csv\n",
              path.c_str(), sweep.written(), shard_tasks, shard, shards, already, sweep.errors(), a.out.c_str());
}

}  // namespace

void AddSweepCommand(CLI::App& app) {
  auto a = std::make_shared<SweepArgs>();
  CLI::App* cmd = app.add_subcommand("sweep", "run every task of a sweep spec (synthesize, infer, score), or merge the results");
  cmd->add_option("SPEC", a->spec, "sweep spec (JSON; README \"fbm sweep\")");
  cmd->add_option("--out", a->out, "folder of the results: spec.json and tasks-I-of-N.jsonl");
  cmd->add_option("--jobs", a->jobs, "captures processed at once (the cores are shared among them)")->capture_default_str();
  cmd->add_option("--shard", a->shard, "run shard I of N (captures c with c mod N = I - 1)")->capture_default_str();
  cmd->add_flag("--resume", a->resume, "skip the tasks already written (a torn last line is cut off)");
  CLI::App* merge = AddSweepMergeCommand(cmd);
  cmd->require_subcommand(0, 1);
  cmd->callback([a, merge] {
    if (merge->parsed()) return;
    if (a->spec.empty() || a->out.empty()) throw CLI::RequiredError(a->spec.empty() ? "SPEC" : "--out");
    RunSweep(*a);
  });
}

}  // namespace fbm::cli
