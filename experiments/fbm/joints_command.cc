// fbm joints FILE model.json: joint centres of an inferred model, and the check of its parent links.
#include <cmath>
#include <cstdio>
#include <iostream>

#include "experiments/fbm/commands.h"
#include "experiments/fbm/progress.h"
#include "fbm/core/error.h"
#include "fbm/io/capture_io.h"
#include "fbm/io/csv_writer.h"
#include "fbm/io/file.h"
#include "fbm/io/model_io.h"
#include "fbm/joints/model_joints.h"

namespace fbm::cli {
namespace {

struct JointsArgs {
  std::string file, model, out, centres, reference = "static";
  double robust_loss_mm = 0.0;
  double min_rom_deg = 2.0;
  int min_frames = 20;
  int threads = 0;
  bool relink = false;
  bool no_hinges = false;
  ReadOptions read{.keep_quality = false};  // no capture is written back
};

std::string Mm(double x) {
  char b[32];
  std::snprintf(b, sizeof b, std::isfinite(x) ? "%.1f" : "-", x);
  return b;
}

void PrintJoints(const ModelJoints& j) {
  std::printf("child parent voted method            status         gap_mm  rom_deg  cond    sd_mm  axis (parent frame) +-deg  flag\n");
  for (const GroupLink& l : j.links) {
    if (l.parent < 0) continue;
    const JointCentre& c = l.joint;
    const Eigen::Matrix3d& cov = c.method == JointMethod::kSphereInChild ? c.covariance_child_mm2 : c.covariance_parent_mm2;
    const std::string sd = c.has_covariance ? Mm(std::sqrt(cov.trace())) : "-";
    char axis[64] = "-";
    const Eigen::Vector3d& ax = c.axis_in_parent.allFinite() ? c.axis_in_parent : c.axis_in_child;
    if (ax.allFinite()) {
      std::snprintf(axis, sizeof axis, "%s(%.2f %.2f %.2f) %s", c.axis_in_parent.allFinite() ? "" : "child ", ax.x(), ax.y(),
                    ax.z(), Mm(c.axis_ci_deg).c_str());
    }
    std::printf("G%-4d G%-5d G%-4d %-17s %-14s %6s %8.1f %6.3f %7s  %-25s %s\n", l.group, l.parent, l.voted_parent,
                JointMethodName(c.method), JointStatusName(c.status), Mm(c.rms_gap_mm).c_str(), c.rom_deg, c.conditioning,
                sd.c_str(), axis, l.flagged ? ("best G" + std::to_string(l.best_candidate)).c_str() : "");
  }
  for (std::size_t g = 0; g < j.poses.size(); ++g) {
    if (!j.poses[g].IsUsable()) std::printf("note: G%zu has no pose: %s\n", g, j.poses[g].message.c_str());
  }
  if (!j.flagged_groups.empty()) std::printf("%zu voted link(s) flagged: another group fits a joint better\n", j.flagged_groups.size());
}

}  // namespace

Trajectories MarkersOfModel(const Capture& cap, const FbmModel& model, const std::string& file, const std::string& model_file) {
  std::vector<int> index;
  for (const std::string& label : model.markers) {
    const int m = cap.FindMarker(label);
    if (m < 0) throw Error(file + ": no marker '" + label + "' of " + model_file);
    index.push_back(m);
  }
  return cap.points.SelectMarkers(index);
}

void AddJointsCommand(CLI::App& app) {
  auto a = std::make_shared<JointsArgs>();
  CLI::App* cmd = app.add_subcommand("joints", "fit joint centres to an inferred model and check its parent links");
  cmd->add_option("FILE", a->file, "the capture the model was inferred from (.c3d, .trc, .tsv)")->required();
  cmd->add_option("MODEL", a->model, "model.json from fbm infer")->required();
  cmd->add_option("-o,--output", a->out, "write joints.json (without: print a table)");
  cmd->add_option("--centres", a->centres, "write the joint centres' world trajectories as CSV (column G<child>)");
  cmd->add_flag("--relink", a->relink, "choose parents by joint residual (minimum spanning tree) instead of votes");
  cmd->add_option("--reference", a->reference, "segment reference shape: static (the model's most static frame) or mean")
      ->capture_default_str();
  cmd->add_option("--robust-loss", a->robust_loss_mm, "Huber loss scale on the joint gap, mm; 0: least squares")
      ->capture_default_str();
  cmd->add_option("--min-rom", a->min_rom_deg, "smallest relative rotation that defines a joint, deg")->capture_default_str();
  cmd->add_option("--min-frames", a->min_frames, "frames a joint fit needs")->capture_default_str();
  cmd->add_option("--threads", a->threads, "threads for the pair fits (0: all)")->capture_default_str();
  cmd->add_flag("--no-hinges", a->no_hinges, "report a hinge as degenerate, without its axis (before issue 15)");
  AddReadOptions(cmd, &a->read);
  cmd->callback([a] {
    CheckOutputPath(a->out, {a->file, a->model});
    CheckOutputPath(a->centres, {a->file, a->model});
    const FbmModel model = ReadModelJson(a->model);
    const Capture cap = ReadCapture(a->file, a->read);
    const Trajectories points = MarkersOfModel(cap, model, a->file, a->model);
    ModelJointsOptions o;
    if (a->reference == "mean") {
      o.poses.reference = ReferenceShape::kMeanShape;
    } else if (a->reference != "static") {
      throw Error("--reference: expected static or mean, got '" + a->reference + "'");
    }
    o.joint.robust_loss_mm = a->robust_loss_mm;
    o.joint.min_rom_deg = a->min_rom_deg;
    o.joint.min_frames = a->min_frames;
    o.relink = a->relink;
    o.joint.fit_hinges = !a->no_hinges;
    o.num_threads = a->threads;
    std::string error;
    if (!o.IsValid(&error)) throw Error(error);
    const long groups = static_cast<long>(model.groups.size());
    Progress progress("fbm joints: pair fits", groups * (groups - 1) / 2, "pairs", 0, Progress::Log::kQuiet);
    o.on_pair_fitted = [&progress] { progress.Advance(); };
    const ModelJoints j = FitModelJoints(o, points, model);
    progress.Finish();
    if (!a->centres.empty()) {
      Capture out;
      out.rate_hz = cap.rate_hz;
      out.first_frame = cap.first_frame;
      std::vector<const GroupLink*> links;
      for (const GroupLink& l : j.links) {
        if (l.parent >= 0) links.push_back(&l);
      }
      out.points = Trajectories(static_cast<int>(links.size()), points.NumFrames());
      for (std::size_t k = 0; k < links.size(); ++k) {
        out.labels.push_back("G" + std::to_string(links[k]->group));
        for (int f = 0; f < points.NumFrames(); ++f) {
          if (links[k]->joint.world_valid[static_cast<std::size_t>(f)]) {
            out.points.SetPosition(static_cast<int>(k), f, links[k]->joint.world_mm[static_cast<std::size_t>(f)]);
          }
        }
      }
      WriteCsv(out, a->centres);
    }
    if (!a->out.empty()) {
      WriteFileAtomically(a->out, ModelJointsToJson(j, model, o).dump(2) + "\n");
      std::printf("wrote %s: %zu joints, %zu flagged\n", a->out.c_str(), j.links.size() - 1, j.flagged_groups.size());
    } else {
      PrintJoints(j);
    }
  });
}

}  // namespace fbm::cli
