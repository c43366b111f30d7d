// Experiment 07: artefact detection from the FBM (`fbm check`, issue 15 part 2) against known
// events.
//
// Per condition and seed: a synthetic capture (fbm synth, 30 s) with `--swaps 2` (labels of two
// random body markers exchanged for 0.2-1 s), into which the driver puts, on distinct body
// markers and only where they are seen:
//   3 spikes  1-3 frames displaced by 20-60 mm in a random direction;
//   2 jumps   0.3-2 s displaced by a constant 60-200 mm (a ghost taken over near the body);
//   2 slides  a displacement of 20-50 mm in a random direction reached linearly over 0.5-1.5 s:
//             one held 1-4 s and then undone over the same time (skin motion beyond the rest of
//             the capture, a loose marker settling back), one held to the end from a frame in
//             the last 10-40 % of the capture (a marker that came off; one off for more than
//             half the capture would define what is usual).
// Each capture is checked with three models: the true marker groups (the detector apart from the
// clustering); the model `fbm infer --method auto` gives on the same capture without the events
// (same seed, no swaps, nothing put in: a clean trial of the same subject, as a lab infers the
// FBM once per subject from a ROM trial and checks every trial with it); and the model auto
// gives on the corrupted capture itself (a marker off for seconds is no longer rigid with its
// group there, so auto leaves it alone in a group and it cannot be checked). The clean capture
// also gives the false findings of a capture without events.
//
// A finding matches an event when they share a marker and their frame spans overlap. Per kind:
// recall (events matched by any finding; also over the checkable events only, whose markers all
// have a group mate in the model), the share of matched events whose best finding has the
// right kind, the mean frame-span IoU of the best match; per model: precision (findings that match
// an event), false findings per minute with events and on the clean captures; Wilson 95 %
// intervals on the pooled counts. Also every labelled real recording of FBM_DATA_DIR listed
// below, inferred with --method auto and checked: its findings by kind (no truth).
//
//   fbm_exp07_artefact_check [--out results/07_artefact_check] [--seeds 20] [--seconds 30] [--seed 1] [--threads 2]
//                            [--z-limit 8] [--no-real]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "experiments/common/experiment_support.h"
#include "fbm/core/data_dir.h"
#include "fbm/core/internal/parallel.h"
#include "fbm/io/capture_io.h"
#include "fbm/io/file.h"
#include "fbm/signal/artefact_check.h"
#include "fbm/structure/pipeline.h"
#include "fbm/synth/synthesize.h"

namespace {

using fbm::ArtefactKind;
using fbm::experiments::Mean;
using fbm::experiments::TrialSeed;
using fbm::experiments::Wilson;

constexpr int kKinds = 4;  // swap, jump, slide, spike (ArtefactKind order)

struct Condition {
  std::string name, body, motion;
  bool sta;
};

struct Event {
  ArtefactKind kind;
  std::vector<int> markers;
  int first = 0, last = 0;
};

// Per capture and model: what matched.
struct Tally {
  int events[kKinds] = {}, detected[kKinds] = {}, kind_right[kKinds] = {};
  int checkable[kKinds] = {}, checkable_detected[kKinds] = {};
  std::vector<double> iou[kKinds];
  int findings = 0, true_findings = 0, clean_findings = 0;
  int found_kind[kKinds] = {};  // findings by kind
  double minutes = 0.0;
};

bool Shares(const std::vector<int>& a, const std::vector<int>& b) {
  for (int x : a) {
    if (std::find(b.begin(), b.end(), x) != b.end()) return true;
  }
  return false;
}

double Iou(int a0, int a1, int b0, int b1) {
  const int inter = std::min(a1, b1) - std::max(a0, b0) + 1;
  const int uni = std::max(a1, b1) - std::min(a0, b0) + 1;
  return inter > 0 ? static_cast<double>(inter) / uni : 0.0;
}

void Score(const std::vector<Event>& events, const fbm::ArtefactCheckResult& found, Tally* t) {
  std::vector<char> finding_true(found.findings.size(), 0);
  for (const Event& e : events) {
    const int k = static_cast<int>(e.kind);
    ++t->events[k];
    bool can = true;
    for (int m : e.markers) can = can && std::find(found.unchecked.begin(), found.unchecked.end(), m) == found.unchecked.end();
    t->checkable[k] += can;
    double best = -1.0;
    bool right = false;
    for (std::size_t i = 0; i < found.findings.size(); ++i) {
      const fbm::ArtefactFinding& f = found.findings[i];
      if (!Shares(f.markers, e.markers) || f.last_frame < e.first || e.last < f.first_frame) continue;
      finding_true[i] = 1;
      const double iou = Iou(f.first_frame, f.last_frame, e.first, e.last);
      if (iou > best) {
        best = iou;
        right = f.kind == e.kind;
      }
    }
    if (best < 0.0) continue;
    ++t->detected[k];
    t->checkable_detected[k] += can;
    t->kind_right[k] += right;
    t->iou[k].push_back(best);
  }
  if (std::getenv("FBM_EXP07_VERBOSE")) {
    for (std::size_t i = 0; i < found.findings.size(); ++i) {
      const fbm::ArtefactFinding& f = found.findings[i];
      std::fprintf(stderr, "%s %s m%d%s %d-%d %s\n", finding_true[i] ? "TRUE " : "FALSE", fbm::ArtefactKindName(f.kind), f.markers[0],
                   f.markers.size() > 1 ? ("+m" + std::to_string(f.markers[1])).c_str() : "", f.first_frame, f.last_frame, f.evidence.c_str());
    }
    for (const Event& e : events) {
      std::fprintf(stderr, "EVENT %s m%d%s %d-%d\n", fbm::ArtefactKindName(e.kind), e.markers[0],
                   e.markers.size() > 1 ? ("+m" + std::to_string(e.markers[1])).c_str() : "", e.first, e.last);
    }
  }
  t->findings += static_cast<int>(found.findings.size());
  for (std::size_t i = 0; i < found.findings.size(); ++i) {
    t->true_findings += finding_true[i];
    ++t->found_kind[static_cast<int>(found.findings[i].kind)];
  }
}

// The model of the true marker groups (ghosts unassigned).
fbm::FbmModel TruthModel(const fbm::synth::SynthResult& r) {
  fbm::FbmModel model;
  model.markers = r.capture.labels;
  const auto& seg = r.truth.structure.marker_segment;
  for (std::size_t s = 0; s < r.truth.structure.segment_names.size(); ++s) {
    fbm::FbmGroup g;
    g.id = static_cast<int>(model.groups.size());
    for (std::size_t m = 0; m < seg.size(); ++m) {
      if (seg[m] == static_cast<int>(s)) g.markers.push_back(static_cast<int>(m));
    }
    if (!g.markers.empty()) model.groups.push_back(g);
  }
  for (std::size_t m = 0; m < seg.size(); ++m) {
    if (seg[m] < 0) model.unassigned.push_back(static_cast<int>(m));
  }
  return model;
}

// Puts the driver's events into `points` (see the top of the file); returns them.
std::vector<Event> InjectEvents(fbm::Trajectories* points, const std::vector<int>& body_markers, std::vector<int> busy,
                                double rate_hz, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  const int frames = points->NumFrames();
  auto direction = [&] { return Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized(); };
  auto pick_marker = [&]() -> int {
    std::vector<int> free;
    for (int m : body_markers) {
      if (std::find(busy.begin(), busy.end(), m) == busy.end()) free.push_back(m);
    }
    if (free.empty()) return -1;
    const int m = free[std::uniform_int_distribution<std::size_t>(0, free.size() - 1)(rng)];
    busy.push_back(m);
    return m;
  };
  auto uniform = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  auto seen_throughout = [&](int m, int first, int last) {
    for (int f = first; f <= last; ++f) {
      if (!points->IsValid(m, f)) return false;
    }
    return true;
  };
  std::vector<Event> events;
  auto displace = [&](int m, int f, const Eigen::Vector3d& d) {
    if (points->IsValid(m, f)) points->SetPosition(m, f, points->Position(m, f) + d);
  };
  for (int k = 0; k < 3; ++k) {  // spikes
    const int m = pick_marker();
    if (m < 0) break;
    const int len = std::uniform_int_distribution<int>(1, 3)(rng);
    int first = 0;
    for (int attempt = 0; attempt < 50; ++attempt) {
      first = std::uniform_int_distribution<int>(10, frames - 10 - len)(rng);
      if (seen_throughout(m, first - 2, first + len + 1)) break;
    }
    const Eigen::Vector3d d = uniform(20.0, 60.0) * direction();
    for (int f = first; f < first + len; ++f) displace(m, f, d);
    events.push_back({ArtefactKind::kSpike, {m}, first, first + len - 1});
  }
  for (int k = 0; k < 2; ++k) {  // jumps
    const int m = pick_marker();
    if (m < 0) break;
    const int len = static_cast<int>(uniform(0.3, 2.0) * rate_hz);
    const int first = std::uniform_int_distribution<int>(10, frames - 10 - len)(rng);
    const Eigen::Vector3d d = uniform(60.0, 200.0) * direction();
    for (int f = first; f < first + len; ++f) displace(m, f, d);
    events.push_back({ArtefactKind::kJump, {m}, first, first + len - 1});
  }
  {  // a transient slide: skin motion beyond the capture's own, or a loose marker that settles back
    const int m = pick_marker();
    if (m >= 0) {
      const int ramp = static_cast<int>(uniform(0.5, 1.5) * rate_hz), hold = static_cast<int>(uniform(1.0, 4.0) * rate_hz);
      const int first = std::uniform_int_distribution<int>(10, frames - 10 - 2 * ramp - hold)(rng);
      const double size = uniform(20.0, 50.0);
      const Eigen::Vector3d d = direction();
      for (int f = first; f < first + 2 * ramp + hold; ++f) {
        const int i = f - first + 1;
        const double w = i < ramp ? static_cast<double>(i) / ramp : i < ramp + hold ? 1.0 : static_cast<double>(2 * ramp + hold - i) / ramp;
        displace(m, f, w * size * d);
      }
      events.push_back({ArtefactKind::kSlide, {m}, first, first + 2 * ramp + hold - 1});
    }
  }
  {  // a marker that comes off and stays off, in the last 10-40 % of the capture
    const int m = pick_marker();
    if (m >= 0) {
      const int first = std::uniform_int_distribution<int>(static_cast<int>(0.6 * frames), static_cast<int>(0.9 * frames))(rng);
      const double ramp = uniform(0.5, 1.5) * rate_hz, size = uniform(20.0, 50.0);
      const Eigen::Vector3d d = direction();
      for (int f = first; f < frames; ++f) displace(m, f, std::min(1.0, (f - first + 1) / ramp) * size * d);
      events.push_back({ArtefactKind::kSlide, {m}, first, frames - 1});
    }
  }
  return events;
}

fbm::synth::SynthOptions Options(const Condition& c, double seconds, std::uint64_t seed, int swaps) {
  fbm::synth::SynthOptions o;
  o.body = c.body;
  if (c.motion == "gait") o.motion.type = fbm::synth::MotionType::kGait;
  o.motion.seconds = seconds;
  o.artefacts = fbm::synth::DemoArtefacts();
  if (!c.sta) {
    o.artefacts.sta_mm_per_rad = 0.0;
    o.artefacts.sta_wobble_mm = 0.0;
    o.artefacts.breathing_mm = 0.0;
  }
  o.artefacts.swaps = swaps;
  o.seed = seed;
  return o;
}

constexpr int kModels = 3;
const char* const kModelNames[kModels] = {"truth_groups", "auto_clean_trial", "auto_same_capture"};

struct Trial {
  Tally tally[kModels];
};

Trial RunTrial(const Condition& c, double seconds, std::uint64_t seed, const fbm::ArtefactCheckOptions& check) {
  Trial out;
  fbm::synth::SynthResult r = fbm::synth::Synthesize(Options(c, seconds, seed, 2));
  std::vector<Event> events;
  std::vector<int> busy, body;
  for (const fbm::synth::LabelSwap& s : r.truth.swaps) {
    events.push_back({ArtefactKind::kSwap, {s.marker_a, s.marker_b}, s.first_frame, s.last_frame});
    busy.push_back(s.marker_a);
    busy.push_back(s.marker_b);
  }
  for (std::size_t m = 0; m < r.truth.structure.marker_segment.size(); ++m) {
    if (r.truth.structure.marker_segment[m] >= 0) body.push_back(static_cast<int>(m));
  }
  const std::vector<Event> injected = InjectEvents(&r.capture.points, body, busy, r.capture.rate_hz, seed ^ 0x9e3779b97f4a7c15ULL);
  events.insert(events.end(), injected.begin(), injected.end());
  fbm::FbmOptions infer;
  infer.method = fbm::FbmMethod::kAuto;
  infer.ranges.num_threads = 1;
  const fbm::synth::SynthResult clean = fbm::synth::Synthesize(Options(c, seconds, seed, 0));
  const fbm::FbmModel clean_model = fbm::InferFbm(infer, clean.capture).model;
  const fbm::FbmModel models[kModels] = {TruthModel(r), clean_model, fbm::InferFbm(infer, r.capture).model};
  for (int i = 0; i < kModels; ++i) {
    Score(events, fbm::CheckArtefacts(check, r.capture.points, models[i]), &out.tally[i]);
    out.tally[i].minutes = seconds / 60.0;
  }
  // False findings without events: the true groups and the clean trial's own model on it.
  out.tally[0].clean_findings = static_cast<int>(fbm::CheckArtefacts(check, clean.capture.points, TruthModel(clean)).findings.size());
  out.tally[1].clean_findings = static_cast<int>(fbm::CheckArtefacts(check, clean.capture.points, clean_model).findings.size());
  out.tally[2].clean_findings = out.tally[1].clean_findings;
  return out;
}

std::string Num(double x, const char* format = "%.3f") {
  if (!std::isfinite(x)) return "nan";
  char b[32];
  std::snprintf(b, sizeof b, format, x);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"experiment 07: artefact detection (fbm check) against known events"};
  std::string out = "results/07_artefact_check";
  int seeds = 20, threads = 2;
  double seconds = 30.0;
  std::uint64_t seed = 1;
  bool no_real = false;
  fbm::ArtefactCheckOptions check;
  app.add_option("--out", out)->capture_default_str();
  app.add_option("--z-limit", check.z_limit, "fbm check --z-limit")->capture_default_str();
  app.add_option("--seeds", seeds, "captures per condition")->capture_default_str();
  app.add_option("--seconds", seconds)->capture_default_str();
  app.add_option("--seed", seed)->capture_default_str();
  app.add_option("--threads", threads)->capture_default_str();
  app.add_flag("--no-real", no_real, "skip the real recordings");
  CLI11_PARSE(app, argc, argv);
  const std::string revision = fbm::experiments::GitRevision(FBM_SOURCE_DIR);
  std::filesystem::create_directories(out);

  const std::vector<Condition> conditions = {{"human_rom_sta", "human", "rom", true},
                                             {"human_rom_no_sta", "human", "rom", false},
                                             {"human_dense_sta", "human-dense", "rom", true},
                                             {"dog_gait_sta", "dog", "gait", true}};
  std::string events_csv =
      "condition,model,kind,events,detected,recall,recall_ci_low,recall_ci_high,checkable,checkable_detected,checkable_recall,"
      "checkable_ci_low,checkable_ci_high,kind_right,kind_accuracy,mean_iou\n";
  std::string findings_csv =
      "condition,model,captures,findings,true_findings,precision,precision_ci_low,precision_ci_high,false_per_minute,"
      "clean_findings,clean_false_per_minute,found_swap,found_jump,found_slide,found_spike\n";
  for (std::size_t ci = 0; ci < conditions.size(); ++ci) {
    const Condition& c = conditions[ci];
    std::vector<Trial> trials(static_cast<std::size_t>(seeds));
    fbm::internal::ParallelFor(trials.size(), [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) trials[i] = RunTrial(c, seconds, TrialSeed(seed, ci, i), check);
    }, 1, static_cast<unsigned>(threads));
    for (int which = 0; which < kModels; ++which) {
      const char* model = kModelNames[which];
      Tally sum;
      for (const Trial& t : trials) {
        const Tally& x = t.tally[which];
        for (int k = 0; k < kKinds; ++k) {
          sum.events[k] += x.events[k];
          sum.detected[k] += x.detected[k];
          sum.checkable[k] += x.checkable[k];
          sum.checkable_detected[k] += x.checkable_detected[k];
          sum.kind_right[k] += x.kind_right[k];
          sum.iou[k].insert(sum.iou[k].end(), x.iou[k].begin(), x.iou[k].end());
          sum.found_kind[k] += x.found_kind[k];
        }
        sum.findings += x.findings;
        sum.true_findings += x.true_findings;
        sum.clean_findings += x.clean_findings;
        sum.minutes += x.minutes;
      }
      for (int k = 0; k < kKinds; ++k) {
        const auto [lo, hi] = Wilson(sum.detected[k], sum.events[k]);
        const auto [clo, chi] = Wilson(sum.checkable_detected[k], sum.checkable[k]);
        events_csv += c.name + "," + model + "," + fbm::ArtefactKindName(static_cast<ArtefactKind>(k)) + "," +
                      std::to_string(sum.events[k]) + "," + std::to_string(sum.detected[k]) + "," +
                      Num(static_cast<double>(sum.detected[k]) / sum.events[k]) + "," + Num(lo) + "," + Num(hi) + "," +
                      std::to_string(sum.checkable[k]) + "," + std::to_string(sum.checkable_detected[k]) + "," +
                      Num(sum.checkable[k] > 0 ? static_cast<double>(sum.checkable_detected[k]) / sum.checkable[k] : NAN) + "," +
                      Num(clo) + "," + Num(chi) + "," +
                      std::to_string(sum.kind_right[k]) + "," +
                      Num(sum.detected[k] > 0 ? static_cast<double>(sum.kind_right[k]) / sum.detected[k] : NAN) + "," +
                      Num(Mean(sum.iou[k])) + "\n";
        std::printf("%-18s %-17s %-6s recall %d/%d (checkable %d/%d) kind %d iou %.2f\n", c.name.c_str(), model,
                    fbm::ArtefactKindName(static_cast<ArtefactKind>(k)), sum.detected[k], sum.events[k], sum.checkable_detected[k],
                    sum.checkable[k], sum.kind_right[k], Mean(sum.iou[k]));
      }
      const auto [plo, phi] = Wilson(sum.true_findings, sum.findings);
      findings_csv += c.name + "," + model + "," + std::to_string(seeds) + "," + std::to_string(sum.findings) + "," +
                      std::to_string(sum.true_findings) + "," +
                      Num(sum.findings > 0 ? static_cast<double>(sum.true_findings) / sum.findings : NAN) + "," + Num(plo) + "," +
                      Num(phi) + "," + Num((sum.findings - sum.true_findings) / sum.minutes) + "," +
                      std::to_string(sum.clean_findings) + "," + Num(sum.clean_findings / sum.minutes) + "," +
                      std::to_string(sum.found_kind[0]) + "," + std::to_string(sum.found_kind[1]) + "," +
                      std::to_string(sum.found_kind[2]) + "," + std::to_string(sum.found_kind[3]) + "\n";
      std::printf("%-18s %-14s precision %d/%d, clean false findings %d in %.1f min\n", c.name.c_str(), model, sum.true_findings,
                  sum.findings, sum.clean_findings, sum.minutes);
      std::fflush(stdout);
    }
  }
  fbm::WriteFileAtomically(out + "/events.csv", events_csv);
  fbm::WriteFileAtomically(out + "/findings.csv", findings_csv);

  // Real recordings: findings by kind (no truth).
  const std::vector<std::string> real = {"btkdata/PiG_Motion-FlatFoot-Full.c3d", "btkdata/mocap36.c3d",
                                         "c3d-org-samples/sample_01/Eb015pi.c3d", "mocaptoolbox/walk2.tsv",
                                         "mocaptoolbox/dance1.tsv", "opensim-models/Gait2354_subject01_walk1.trc",
                                         "opensim-models/Hamner_subject02_running.trc", "c3d-org-samples/sample_13/Dance.c3d"};
  std::string real_csv = "file,markers,frames,rate_hz,groups,checked,unchecked,swap,jump,slide,spike,off_marker_frames\n";
  nlohmann::json real_findings = nlohmann::json::object();
  const std::string data = fbm::DataDir();
  for (const std::string& rel : real) {
    const std::string path = data + "/" + rel;
    if (no_real || !std::filesystem::exists(path)) {
      std::printf("real: %s skipped (%s)\n", rel.c_str(), no_real ? "--no-real" : "not in FBM_DATA_DIR");
      continue;
    }
    try {
      std::vector<std::string> dropped;
      const fbm::Capture cap = fbm::DropNeverSeenMarkers(fbm::ReadCapture(path, fbm::ReadOptions{}), &dropped);
      fbm::FbmOptions infer;
      infer.method = fbm::FbmMethod::kAuto;
      const fbm::FbmModel model = fbm::InferFbm(infer, cap).model;
      std::vector<int> index;
      for (const std::string& l : model.markers) index.push_back(cap.FindMarker(l));
      const fbm::Trajectories points = cap.points.SelectMarkers(index);
      const fbm::ArtefactCheckResult r = fbm::CheckArtefacts(check, points, model);
      int counts[kKinds] = {};
      for (const auto& f : r.findings) ++counts[static_cast<int>(f.kind)];
      real_csv += rel + "," + std::to_string(model.markers.size()) + "," + std::to_string(cap.NumFrames()) + "," + Num(cap.rate_hz, "%g") +
                  "," + std::to_string(model.groups.size()) + "," + std::to_string(r.checked_markers) + "," +
                  std::to_string(r.unchecked.size()) + "," + std::to_string(counts[0]) + "," + std::to_string(counts[1]) + "," +
                  std::to_string(counts[2]) + "," + std::to_string(counts[3]) + "," + std::to_string(r.off_frames) + "\n";
      real_findings[rel] = fbm::ArtefactCheckToJson(r, model, check, static_cast<int>(cap.first_frame), cap.rate_hz)["findings"];
      std::printf("real: %s: %zu findings (%d swap, %d jump, %d slide, %d spike), %d checked, %zu unchecked\n", rel.c_str(),
                  r.findings.size(), counts[0], counts[1], counts[2], counts[3], r.checked_markers, r.unchecked.size());
    } catch (const std::exception& e) {
      std::printf("real: %s: %s\n", rel.c_str(), e.what());
    }
  }
  fbm::WriteFileAtomically(out + "/real.csv", real_csv);
  fbm::WriteFileAtomically(out + "/real_findings.json", real_findings.dump(1) + "\n");
  nlohmann::json run = {{"experiment", "07_artefact_check"}, {"seeds", seeds},       {"seconds", seconds},
                        {"seed", seed},                     {"threads", threads},   {"git_revision", revision},
                        {"check_options", check.ToJson()}};
  fbm::WriteFileAtomically(out + "/run.json", run.dump(2) + "\n");
  std::printf("wrote %s/events.csv, findings.csv, real.csv, real_findings.json, run.json\n", out.c_str());
  return 0;
}
