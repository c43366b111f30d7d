// fbm infer FILE: the seed paper's FBM inference on one capture.
#include <cstdio>
#include <iostream>

#include "experiments/fbm/commands.h"
#include "experiments/fbm/infer_options.h"
#include "experiments/fbm/progress.h"
#include "fbm/core/error.h"
#include "fbm/io/capture_io.h"
#include "fbm/io/file.h"
#include "fbm/io/model_io.h"
#include "fbm/structure/pipeline.h"

namespace fbm::cli {
namespace {

struct InferCommandArgs {
  std::string file, model_out, dot_out, matrices_prefix;
  bool drop_unseen = false, strict = false;
  ReadOptions read{.keep_quality = false};  // no capture is written back
  InferArgs infer;
};

}  // namespace

void PrintModelSummary(const FbmModel& m) {
  std::printf("%s: %d markers, %d frames at %.4g Hz\n", m.source.file.c_str(), m.source.markers, m.source.frames,
              m.source.rate_hz);
  std::printf("method %s\n", m.method.c_str());
  for (const FbmThreshold* t : {&m.distance_threshold, &m.coherence_threshold}) {
    if (t->criterion.empty()) continue;  // a criterion the method did not use (auto's R^c)
    std::printf("threshold %-9s T = %.4g (s = %g, mu1 = %.4g, o = %.4g%s, %zu components by %s over %d pairs)%s%s\n",
                t->criterion.c_str(), t->value, t->s, t->mu1, t->crossing, t->transform == "log" ? " in log" : "",
                t->components.size(), t->selector.c_str(), t->num_values, t->note.empty() ? "" : ": ", t->note.c_str());
  }
  std::printf("peak marker P0: %s; %zu groups, root G%d\n\n", m.markers[m.peak_marker].c_str(), m.groups.size(),
              m.root_group);
  // The votes chose the parents of the paper's method; auto's joint tree did not.
  const bool by_votes = m.method != "auto";
  for (const auto& g : m.groups) {
    std::string markers;
    for (std::size_t k = 0; k < g.markers.size(); ++k) markers += (k ? " " : "") + m.markers[g.markers[k]];
    std::string parent = g.parent < 0 ? "root" : "parent G" + std::to_string(g.parent);
    if (g.parent >= 0 && by_votes) {
      int total = 0;
      for (const auto& [h, c] : g.votes) total += c;
      const auto it = g.votes.find(g.parent);
      parent += " (" + std::to_string(it == g.votes.end() ? 0 : it->second) + "/" + std::to_string(total) + " votes)";
    }
    std::printf("G%-3d %-28s %s\n", g.id, parent.c_str(), markers.c_str());
  }
  if (!m.unassigned.empty()) {
    std::string u;
    for (int k : m.unassigned) u += " " + m.markers[k];
    std::printf("unassigned:%s\n", u.c_str());
  }
  if (!m.computed.empty()) {
    std::string u;
    for (int k : m.computed) u += " " + m.markers[k];
    std::printf("computed (left out):%s\n", u.c_str());
  }
  if (!m.axis_markers.empty()) {
    std::string u;
    for (int k : m.axis_markers) u += " " + m.markers[k];
    std::printf("axis markers (rigid with both parts of a joint, in the parent's group):%s\n", u.c_str());
  }
  for (const auto& n : m.source.notes) std::printf("note: %s\n", n.c_str());
  for (const auto& n : m.notes) std::printf("note: %s\n", n.c_str());
}

void AddInferCommand(CLI::App& app) {
  auto a = std::make_shared<InferCommandArgs>();
  CLI::App* cmd = app.add_subcommand("infer", "infer the FBM (body parts and their tree) of a capture");
  cmd->add_option("FILE", a->file, "capture (.c3d, .trc, .tsv)")->required();
  cmd->add_option("-o,--output", a->model_out, "write the model as JSON (without: print a summary)");
  cmd->add_option("--dot", a->dot_out, "write the tree as Graphviz DOT");
  cmd->add_option("--matrices", a->matrices_prefix, "write PREFIX_distance_range.csv and PREFIX_coherence_range.csv");
  AddInferOptions(cmd, &a->infer);
  cmd->add_flag("--drop-unseen", a->drop_unseen, "drop markers that are valid in no frame (the default; kept for scripts)");
  cmd->add_flag("--strict", a->strict, "refuse a capture with a marker that is valid in no frame instead of dropping it");
  AddReadOptions(cmd, &a->read);
  cmd->callback([a] {
    for (const auto& out : {a->model_out, a->dot_out,
                            a->matrices_prefix.empty() ? std::string() : a->matrices_prefix + "_distance_range.csv"}) {
      CheckOutputPath(out, {a->file});
    }
    Capture cap = ReadCapture(a->file, a->read);
    FbmOptions o = InferOptionsFromArgs(a->infer);
    if (o.method == FbmMethod::kAuto && (a->infer.s || a->infer.s_distance || a->infer.s_coherence)) {
      std::fprintf(stderr, "fbm: note: --s, --s-distance and --s-coherence belong to --method paper; auto has no s\n");
    }
    std::vector<std::string> dropped;
    if (!a->strict) cap = DropNeverSeenMarkers(std::move(cap), &dropped);
    if (!dropped.empty()) {
      std::fprintf(stderr, "fbm: note: %s: %zu markers are never seen and were dropped (--strict refuses):", a->file.c_str(),
                   dropped.size());
      for (std::size_t k = 0; k < dropped.size() && k < 8; ++k) std::fprintf(stderr, " %s", dropped[k].c_str());
      std::fprintf(stderr, "%s\n", dropped.size() > 8 ? " ..." : "");
    }
    ApplyCaptureInferOptions(a->infer, cap, a->file, &o);
    o.keep_coherence_range = !a->matrices_prefix.empty();

    // A bar over the pairs on a terminal when it takes more than a second; quiet otherwise.
    const long markers = cap.NumMarkers();
    Progress progress("fbm infer: pairwise ranges", markers * (markers - 1) / 2, "pairs", 0, Progress::Log::kQuiet);
    o.ranges.on_pairs_done = [&progress](std::size_t n) { progress.Advance(static_cast<long>(n)); };
    FbmResult r = InferFbm(o, cap);
    progress.Finish();
    r.model.unseen = dropped;
    if (!dropped.empty()) r.model.notes.push_back(std::to_string(dropped.size()) + " never-seen markers dropped (unseen)");
    if (!a->matrices_prefix.empty()) {
      WriteFileAtomically(a->matrices_prefix + "_distance_range.csv",
                          EncodeLabelledMatrixCsv(cap.labels, r.ranges.distance_range));
      WriteFileAtomically(a->matrices_prefix + "_coherence_range.csv",
                          EncodeLabelledMatrixCsv(cap.labels, r.ranges.coherence_range));
    }
    if (!a->dot_out.empty()) WriteFileAtomically(a->dot_out, ModelToDot(r.model));
    if (!a->model_out.empty()) {
      WriteModelJson(r.model, a->model_out);
      std::printf("wrote %s: %zu groups\n", a->model_out.c_str(), r.model.groups.size());
    } else {
      if (!dropped.empty()) std::printf("dropped %zu never-seen markers\n", dropped.size());
      PrintModelSummary(r.model);
    }
  });
}

}  // namespace fbm::cli
