// fbm fill CAPTURE model.json -o filled.c3d: every gap the FBM can fill, filled (gap_fill.h), each
// filled sample marked.
#include <cstdio>
#include <filesystem>

#include "experiments/fbm/commands.h"
#include "fbm/core/error.h"
#include "fbm/io/capture_io.h"
#include "fbm/io/file.h"
#include "fbm/io/internal/text.h"
#include "fbm/io/model_io.h"
#include "fbm/joints/model_joints.h"
#include "fbm/signal/gap_fill.h"

namespace fbm::cli {
namespace {

// The runs of filled samples: marker, first and last frame (as the file counts frames), method.
std::string FillReportCsv(const GapFillResult& r, const FbmModel& model, std::int64_t first_frame) {
  std::string out = "marker,first_frame,last_frame,frames,method\n";
  const int N = r.filled.NumFrames();
  for (std::size_t m = 0; m < model.markers.size(); ++m) {
    for (int f = 0; f < N;) {
      const FillMethod k = r.MethodAt(static_cast<int>(m), f);
      int e = f;
      while (e + 1 < N && r.MethodAt(static_cast<int>(m), e + 1) == k) ++e;
      if (k != FillMethod::kMeasured) {
        out += internal::CsvField(model.markers[m]) + "," + std::to_string(first_frame + f) + "," + std::to_string(first_frame + e) +
               "," + std::to_string(e - f + 1) + "," + FillMethodName(k) + "\n";
      }
      f = e + 1;
    }
  }
  return out;
}

}  // namespace

void AddFillCommand(CLI::App& app) {
  struct Args {
    std::string capture, model, out, report;
    GapFillOptions fill;
    bool no_joints = false;
    ReadOptions read;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("fill", "fill the gaps of a capture from its FBM (group mates, joint centres)");
  cmd->add_option("CAPTURE", a->capture, "the capture the model was inferred from (.c3d, .trc, .tsv)")->required();
  cmd->add_option("MODEL", a->model, "model.json from fbm infer")->required();
  cmd->add_option("-o,--output", a->out, "the filled capture (.c3d, .trc, .tsv, .csv)")->required();
  cmd->add_option("--report", a->report, "the filled runs as CSV (marker, frames, method); default: OUTPUT.fills.csv");
  cmd->add_option("--max-gap", a->fill.max_gap_seconds, "gaps longer than this stay gaps, s (0: no limit)")->capture_default_str();
  cmd->add_option("--max-interpolation", a->fill.max_interpolation_frames,
                  "runs without donors up to this many frames are interpolated (cubic Hermite; 0: never)")
      ->capture_default_str();
  cmd->add_option("--reference-frames", a->fill.reference_frames, "reference frames on each side of a gap")->capture_default_str();
  cmd->add_option("--min-donors", a->fill.min_donors, "seen group mates and joint centres a rigid fill needs (>= 3)")
      ->capture_default_str();
  cmd->add_flag("--no-joints", a->no_joints, "do not use joint centres of the parent and child groups as donors");
  AddReadOptions(cmd, &a->read);
  cmd->callback([a] {
    const std::string report = a->report.empty() ? a->out + ".fills.csv" : a->report;
    CheckOutputPath(a->out, {a->capture, a->model});
    CheckOutputPath(report, {a->capture, a->model, a->out});
    a->fill.use_joints = !a->no_joints;
    std::string error;
    if (!a->fill.IsValid(&error)) throw Error(error);
    const FbmModel model = ReadModelJson(a->model);
    const Capture cap = ReadCapture(a->capture, a->read);
    const Trajectories points = MarkersOfModel(cap, model, a->capture, a->model);
    const double rate = cap.rate_hz > 0 ? cap.rate_hz : 100.0;
    // The joints are donors only: a capture without a gap does not need them fitted.
    const bool any_gap = points.NumValidSamples() < static_cast<std::int64_t>(points.NumMarkers()) * points.NumFrames();
    ModelJoints joints;
    if (a->fill.use_joints && any_gap) joints = FitModelJoints(ModelJointsOptions{}, points, model);
    const GapFillResult r = FillGaps(a->fill, points, model, a->fill.use_joints && any_gap ? &joints : nullptr, rate);

    // The output: the capture with the model's markers replaced by their filled trajectories.
    // C3D marks a filled sample as the specification allows: residual word 0 (camera mask 0,
    // residual 0: "interpolated, filtered or otherwise modified"); a measured sample keeps its
    // residual and cameras.
    Capture out = cap;
    const int N = cap.NumFrames();
    if (!out.HasQuality()) {
      out.residual_steps.assign(static_cast<std::size_t>(cap.NumMarkers()) * N, 0);
      out.camera_masks.assign(static_cast<std::size_t>(cap.NumMarkers()) * N, 0);
    }
    if (out.c3d_point_scale <= 0) out.c3d_point_scale = 0.1;
    // A measured sample without a residual (none in the source, or word 0) gets one step, so
    // that word 0 in the output means filled.
    for (int m = 0; m < cap.NumMarkers(); ++m) {
      for (int f = 0; f < N; ++f) {
        const std::size_t i = static_cast<std::size_t>(m) * N + f;
        if (cap.points.IsValid(m, f) && out.residual_steps[i] == 0 && out.camera_masks[i] == 0) out.residual_steps[i] = 1;
      }
    }
    for (std::size_t m = 0; m < model.markers.size(); ++m) {
      const int k = cap.FindMarker(model.markers[m]);
      for (int f = 0; f < N; ++f) {
        const FillMethod method = r.MethodAt(static_cast<int>(m), f);
        if (method == FillMethod::kMeasured || method == FillMethod::kMissing) continue;
        out.points.SetPosition(k, f, r.filled.Position(static_cast<int>(m), f));
        const std::size_t i = static_cast<std::size_t>(k) * N + f;
        out.residual_steps[i] = 0;
        out.camera_masks[i] = 0;
      }
    }
    WriteCapture(out, a->out);
    WriteFileAtomically(report, FillReportCsv(r, model, cap.first_frame));

    std::printf("marker                     gaps  missing    rigid    joint   interp     left\n");
    MarkerFill total;
    for (std::size_t m = 0; m < model.markers.size(); ++m) {
      const MarkerFill& s = r.markers[m];
      total.gaps += s.gaps;
      total.missing_frames += s.missing_frames;
      total.rigid += s.rigid;
      total.joint += s.joint;
      total.interpolated += s.interpolated;
      total.left += s.left;
      if (s.gaps == 0) continue;
      std::printf("%-24s %6d %8d %8d %8d %8d %8d\n", model.markers[m].c_str(), s.gaps, s.missing_frames, s.rigid, s.joint,
                  s.interpolated, s.left);
    }
    std::printf("%-24s %6d %8d %8d %8d %8d %8d\n", "all", total.gaps, total.missing_frames, total.rigid, total.joint,
                total.interpolated, total.left);
    std::printf("wrote %s (%d samples filled, %d left missing) and %s\n", a->out.c_str(),
                total.rigid + total.joint + total.interpolated, total.left, report.c_str());
  });
}

}  // namespace fbm::cli
