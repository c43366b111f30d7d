// Experiment 02: accuracy of the joint centres against ground truth (issue 6, part 4).
//
// Table A, the protocol of Ehrig et al. 2006 (J. Biomech. 39, 2798-2809): one ball joint between
// two moving segments, four markers per segment, 1 mm isotropic marker noise, spherical ranges
// of motion from 5 to 90 deg, `--trials` trials per range. Our reading of the protocol (the
// paper's exact cluster geometry is not reproduced here): each segment carries a regular
// tetrahedron of markers 50 mm from its centre, randomly oriented per trial, centred 150 mm
// from the joint along the segment's axis; the parent turns through up to 15 deg and moves
// 100 mm; the child swings relative to the parent in a star of 8 arcs (0 -> ROM -> 0 in the
// directions 0, 45, ..., 315 deg) followed by a circumduction at ROM, 500 frames in all. The
// error of a trial is the centre's error in the parent frame (CentreError below); the mean error
// of the world trajectory, which adds each frame's pose noise, is given beside it. Methods: SCoRE
// with the static-frame reference shape (the default), SCoRE with the mean shape, and the sphere
// fit of one child marker (the estimator used for groups of one or two markers), whose bias
// this shows.
//
// Table B, full synthetic bodies: the 14 joints of the built-in bodies human (43 markers, 2 on
// each thigh and shank) and human-dense (120 markers), from their true marker groups (so that
// joint fitting is measured apart from clustering), ROM motion, 0.5 mm noise, without and with
// soft-tissue artefact (10 mm/rad + 2 mm wobble), `--bodies` subjects each. Elbows, knees and
// ankles of these bodies are hinges: fitted as hinges (issue 15, part 3), scored by the angle
// between the fitted and the true axis (world, per frame, mean), the distance of the true centre
// from the fitted axis, and whether the true angle lies within the fit's 95 % bootstrap interval.
//
// Table C, parent links on inferred models (default `fbm infer`) of the same captures: rooted
// accuracy of the voted tree and of the relinked tree, and how the flags relate to wrong links.
//
//   fbm_exp02_joint_centres [--out DIR] [--trials N] [--bodies N] [--seed S] [--threads N]
// FBM_EXP02_VERBOSE=1 prints every body joint fit (status, conditioning, ratio) to stderr.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <random>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "experiments/common/experiment_support.h"
#include "fbm/core/internal/parallel.h"
#include "fbm/io/file.h"
#include "fbm/joints/model_joints.h"
#include "fbm/stats/rigid_fit.h"
#include "fbm/structure/pipeline.h"
#include "fbm/structure/score.h"
#include "fbm/synth/synthesize.h"

namespace {

using fbm::experiments::Quantile;
using fbm::experiments::QuantileInterval;
using fbm::experiments::TrialSeed;
using fbm::experiments::Wilson;

constexpr double kDeg = M_PI / 180.0;

// ---- Table A -------------------------------------------------------------------------------

struct EhrigErrors {
  double score_static = NAN, score_mean = NAN, sphere = NAN;             // centre error, parent frame
  double world_static = NAN, world_mean = NAN, world_sphere = NAN;       // world trajectory error
  bool usable_static = false, usable_mean = false, usable_sphere = false;
};

// The error of a centre fixed in the parent frame: mean over frames of |T(t) c - truth(t)|, with
// T(t) the exact (noise-free) pose of the parent's reference shape, so that the per-frame pose
// noise, common to every method, does not mask the error of the estimate itself.
double CentreError(const Eigen::Vector3d& c_parent, const fbm::SegmentPoses& parent, const fbm::Trajectories& clean,
                   const std::vector<Eigen::Vector3d>& truth) {
  if (!c_parent.allFinite()) return NAN;
  double sum = 0.0;
  Eigen::Matrix3Xd to(3, static_cast<Eigen::Index>(parent.markers.size()));
  for (std::size_t f = 0; f < truth.size(); ++f) {
    for (std::size_t i = 0; i < parent.markers.size(); ++i) to.col(static_cast<Eigen::Index>(i)) = clean.Position(parent.markers[i], static_cast<int>(f));
    const fbm::RigidFit fit = fbm::FitRigidTransform(parent.marker_in_segment, to);
    sum += (fit.b_from_a * c_parent - truth[f]).norm();
  }
  return sum / static_cast<double>(truth.size());
}

Eigen::Matrix3Xd Tetrahedron(std::mt19937_64& rng, const Eigen::Vector3d& centre, double radius_mm) {
  std::normal_distribution<double> g;
  const Eigen::Matrix3d r = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
  Eigen::Matrix3Xd t(3, 4);
  t << 1, 1, -1, -1, 1, -1, 1, -1, 1, -1, -1, 1;
  return ((r * t) * (radius_mm / std::sqrt(3.0))).colwise() + centre;
}

double MeanWorldError(const fbm::JointCentre& j, const std::vector<Eigen::Vector3d>& truth) {
  double sum = 0.0;
  int n = 0;
  for (std::size_t f = 0; f < truth.size(); ++f) {
    if (!j.world_valid[f]) continue;
    sum += (j.world_mm[f] - truth[f]).norm();
    ++n;
  }
  return n > 0 ? sum / n : NAN;
}

EhrigErrors EhrigTrial(double rom_deg, double noise_mm, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(0.0, 2.0 * M_PI);
  const Eigen::Matrix3Xd parent_markers = Tetrahedron(rng, Eigen::Vector3d(0, 0, 150), 50.0);
  const Eigen::Matrix3Xd child_markers = Tetrahedron(rng, Eigen::Vector3d(0, 0, -150), 50.0);
  constexpr int kArcFrames = 50, kCircleFrames = 100, kFrames = 8 * kArcFrames + kCircleFrames;
  const double theta = rom_deg * kDeg;
  // Parent motion: smooth rotation (up to 15 deg about a drifting axis) and translation (100 mm).
  const Eigen::Vector3d phase(u(rng), u(rng), u(rng));
  fbm::Trajectories t(8, kFrames), clean(8, kFrames);
  std::vector<Eigen::Vector3d> truth(kFrames);
  for (int f = 0; f < kFrames; ++f) {
    const double s = static_cast<double>(f) / kFrames;
    Eigen::Isometry3d world_from_parent = Eigen::Isometry3d::Identity();
    const Eigen::Vector3d w(std::sin(2 * M_PI * s + phase.x()), std::sin(4 * M_PI * s + phase.y()),
                            std::sin(6 * M_PI * s + phase.z()));
    world_from_parent.linear() = Eigen::AngleAxisd(15.0 * kDeg * w.norm() / std::sqrt(3.0), w.normalized()).toRotationMatrix();
    world_from_parent.translation() = Eigen::Vector3d(100.0 * std::sin(2 * M_PI * s), 50.0 * std::cos(2 * M_PI * s), 1000.0);
    double swing, direction;
    if (f < 8 * kArcFrames) {
      swing = theta * std::sin(M_PI * (f % kArcFrames) / kArcFrames);
      direction = (f / kArcFrames) * M_PI / 4.0;
    } else {
      swing = theta;
      direction = 2.0 * M_PI * (f - 8 * kArcFrames) / kCircleFrames;
    }
    const Eigen::Matrix3d rel =
        Eigen::AngleAxisd(swing, Eigen::Vector3d(std::cos(direction), std::sin(direction), 0.0)).toRotationMatrix();
    Eigen::Isometry3d world_from_child = world_from_parent;
    world_from_child.linear() = world_from_parent.linear() * rel;
    truth[static_cast<std::size_t>(f)] = world_from_parent.translation();
    for (int m = 0; m < 8; ++m) {
      const Eigen::Vector3d x = m < 4 ? world_from_parent * Eigen::Vector3d(parent_markers.col(m))
                                      : world_from_child * Eigen::Vector3d(child_markers.col(m - 4));
      clean.SetPosition(m, f, x);
      t.SetPosition(m, f, x + Eigen::Vector3d(noise_mm * g(rng), noise_mm * g(rng), noise_mm * g(rng)));
    }
  }
  EhrigErrors out;
  const fbm::JointCentreOptions jo;
  for (fbm::ReferenceShape ref : {fbm::ReferenceShape::kMostStaticFrame, fbm::ReferenceShape::kMeanShape}) {
    fbm::SegmentPosesOptions po;
    po.reference = ref;
    const fbm::SegmentPoses parent = fbm::ComputeSegmentPoses(po, t, {0, 1, 2, 3}, 0);
    const fbm::SegmentPoses child = fbm::ComputeSegmentPoses(po, t, {4, 5, 6, 7}, 0);
    const fbm::JointCentre j = fbm::FitJointCentreScore(jo, parent, child);
    if (ref == fbm::ReferenceShape::kMostStaticFrame) {
      out.score_static = CentreError(j.centre_in_parent, parent, clean, truth);
      out.world_static = MeanWorldError(j, truth);
      out.usable_static = j.IsUsable();
      const fbm::JointCentre s = fbm::FitJointCentreSphere(jo, parent, t, {4}, false);
      out.sphere = CentreError(s.centre_in_parent, parent, clean, truth);
      out.world_sphere = MeanWorldError(s, truth);
      out.usable_sphere = s.IsUsable();
    } else {
      out.score_mean = CentreError(j.centre_in_parent, parent, clean, truth);
      out.world_mean = MeanWorldError(j, truth);
      out.usable_mean = j.IsUsable();
    }
  }
  return out;
}

// ---- Tables B and C -------------------------------------------------------------------------

struct BodyJointError {
  std::string joint;  // child segment name
  std::string method;
  std::string status;
  bool usable = false;
  double error_mm = NAN;
  double axis_error_mm = NAN;  // distance of the true centre from the line through the estimate
                               // along the hinge axis (else the weak direction): what a hinge identifies
  bool true_hinge = false;     // the body's joint is a hinge
  bool hinge_fit = false;      // the fit reports a hinge
  double axis_angle_deg = NAN; // hinge fits of true hinges: angle between fitted and true axis
  double axis_ci_deg = NAN;    // the fit's 95 % interval of that angle
};

struct BodyOutcome {
  std::vector<BodyJointError> joints;
  int links = 0, voted_correct = 0, relinked_correct = 0;
  int flagged = 0, flagged_wrong = 0, wrong = 0;
  int flagged_no_motion = 0;  // flags that say "no relative motion to the voted parent"
};

// Is group g's link to p right? (score.h's rule: the parent's segment is the true parent of g's
// segment, or the same segment.)
bool LinkCorrect(const fbm::StructureScore& s, const fbm::ReferenceStructure& truth, int g, int p) {
  const int sg = s.group_segment[static_cast<std::size_t>(g)], sp = s.group_segment[static_cast<std::size_t>(p)];
  return sg >= 0 && sp >= 0 && (sp == sg || truth.segment_parent[static_cast<std::size_t>(sg)] == sp);
}

BodyOutcome BodyTrial(const std::string& body, bool sta, std::uint64_t seed) {
  fbm::synth::SynthOptions o;
  o.body = body;
  o.motion.seconds = 60;
  o.artefacts.noise_mm = 0.5;
  if (sta) {
    o.artefacts.sta_mm_per_rad = 10;
    o.artefacts.sta_wobble_mm = 2;
  }
  o.seed = seed;
  const fbm::synth::SynthResult r = fbm::synth::Synthesize(o);
  const fbm::ReferenceStructure& truth = r.truth.structure;
  const fbm::Trajectories& points = r.capture.points;
  BodyOutcome out;

  // B: the true groups.
  const int segments = static_cast<int>(truth.segment_names.size());
  std::vector<fbm::SegmentPoses> poses;
  for (int s = 0; s < segments; ++s) {
    std::vector<int> m;
    for (std::size_t i = 0; i < truth.marker_segment.size(); ++i) {
      if (truth.marker_segment[i] == s) m.push_back(static_cast<int>(i));
    }
    poses.push_back(fbm::ComputeSegmentPoses(fbm::SegmentPosesOptions{}, points, m, 0));
  }
  const fbm::JointCentreOptions jo;
  for (int s = 0; s < segments; ++s) {
    const int p = r.truth.anatomical_parent[static_cast<std::size_t>(s)];
    if (p < 0) continue;
    const fbm::JointCentre j = fbm::FitJointCentre(jo, poses[static_cast<std::size_t>(p)], poses[static_cast<std::size_t>(s)], points);
    std::vector<Eigen::Vector3d> true_world;
    for (int f = 0; f < r.truth.world_from_segment.NumFrames(); ++f) true_world.push_back(r.truth.world_from_segment(f, s).translation());
    // The weak direction lives in the child frame (SCoRE, sphere in child) or the parent frame;
    // a hinge's axis in the frame of a group with a pose (the child's for SCoRE).
    const bool in_parent = j.method == fbm::JointMethod::kSphereInParent;
    const fbm::SegmentPoses& frame_poses = poses[static_cast<std::size_t>(in_parent ? p : s)];
    const Eigen::Vector3d axis = !j.IsHinge() ? j.weak_direction : in_parent ? j.axis_in_parent : j.axis_in_child;
    const fbm::synth::Joint& true_joint = r.body.segments[static_cast<std::size_t>(s)].joint;
    const bool true_hinge = true_joint.type == fbm::synth::JointType::kHinge;
    // Compared in the true frame of the same segment, so that each frame's pose noise (common
    // to every estimate) does not mask the estimate's own error: the estimated segment frame
    // sits in the true one at a fixed transform (its reference shape), the mean of
    // true_from_estimated over the frames (rotation: the nearest one to the mean).
    const int g = in_parent ? p : s;
    Eigen::Matrix3d rotation_sum = Eigen::Matrix3d::Zero();
    Eigen::Vector3d shift_sum = Eigen::Vector3d::Zero();
    int axis_n = 0;
    for (std::size_t f = 0; f < true_world.size(); ++f) {
      if (!frame_poses.valid[f]) continue;
      const Eigen::Isometry3d d = r.truth.world_from_segment(static_cast<int>(f), g).inverse() * frame_poses.world_from_segment[f];
      rotation_sum += d.linear();
      shift_sum += d.translation();
      ++axis_n;
    }
    double axis_distance = NAN, axis_angle = NAN;
    const Eigen::Vector3d centre = in_parent ? j.centre_in_parent : j.centre_in_child;
    if (axis_n > 0 && centre.allFinite() && axis.allFinite()) {
      const Eigen::Matrix3d q = fbm::NearestRotation(rotation_sum / axis_n);
      const Eigen::Vector3d a = (q * axis).normalized(), point = q * centre + shift_sum / axis_n;
      // The true centre: the child's origin; in the parent's frame, where the body puts it. A
      // hinge's axis is fixed in the parent's frame at rest (synth/body.h), and so in the child's.
      const Eigen::Vector3d truth_point =
          g == s ? Eigen::Vector3d::Zero() : Eigen::Vector3d(r.body.segments[static_cast<std::size_t>(s)].joint_in_parent_mm);
      const Eigen::Vector3d e = truth_point - point;
      axis_distance = (e - a * a.dot(e)).norm();
      axis_angle = std::acos(std::clamp(std::abs(a.dot(true_joint.axis.normalized())), 0.0, 1.0)) / kDeg;
    }
    const bool scored = true_hinge && j.IsHinge() && std::isfinite(axis_angle);
    out.joints.push_back({truth.segment_names[static_cast<std::size_t>(s)], fbm::JointMethodName(j.method),
                          fbm::JointStatusName(j.status), j.IsUsable(), MeanWorldError(j, true_world),
                          axis_distance, true_hinge, j.IsHinge(), scored ? axis_angle : NAN, scored ? j.axis_ci_deg : NAN});
    if (std::getenv("FBM_EXP02_VERBOSE")) std::fprintf(stderr, "%s: %s %s\n", truth.segment_names[static_cast<std::size_t>(s)].c_str(), fbm::JointStatusName(j.status), (j.message + " cond " + std::to_string(j.conditioning) + " rom " + std::to_string(j.rom_deg) + " ratio " + std::to_string(j.weak_spread_ratio) + " gap " + std::to_string(j.rms_gap_mm) + " radii " + (j.radii_mm.empty() ? std::string("-") : std::to_string(j.radii_mm[0]) + "/" + std::to_string(j.radii_mm.back()))).c_str());
  }

  // C: the inferred model, voted and relinked.
  const fbm::FbmResult inferred = fbm::InferFbm(fbm::FbmOptions{}, r.capture);
  fbm::ModelJointsOptions mo;
  mo.relink = true;
  mo.num_threads = 1;
  const fbm::ModelJoints mj = fbm::FitModelJoints(mo, points, inferred.model);
  const fbm::StructureScore score = fbm::ScoreStructure(inferred.model, truth);
  for (const fbm::GroupLink& l : mj.links) {
    if (l.voted_parent < 0) continue;
    ++out.links;
    const bool voted_ok = LinkCorrect(score, truth, l.group, l.voted_parent);
    out.voted_correct += voted_ok;
    out.relinked_correct += LinkCorrect(score, truth, l.group, l.parent);
    out.wrong += !voted_ok;
    out.flagged += l.flagged;
    out.flagged_wrong += l.flagged && !voted_ok;
    out.flagged_no_motion += l.flagged && l.flag_reason.rfind("no relative motion", 0) == 0;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"experiment 02: joint centres against ground truth"};
  std::string out = "results/02_joint_centres";
  int trials = 1000, bodies = 20, threads = 2;
  double noise_mm = 1.0;
  std::uint64_t seed = 1;
  std::vector<double> roms = {5, 10, 20, 30, 45, 60, 90};
  app.add_option("--out", out)->capture_default_str();
  app.add_option("--trials", trials, "trials per range of motion (table A)")->capture_default_str();
  app.add_option("--bodies", bodies, "synthetic subjects per condition (tables B, C)")->capture_default_str();
  app.add_option("--roms", roms, "ranges of motion, deg")->capture_default_str();
  app.add_option("--noise", noise_mm, "marker noise of table A, mm")->capture_default_str();
  app.add_option("--seed", seed)->capture_default_str();
  app.add_option("--threads", threads)->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  const std::string revision = fbm::experiments::GitRevision(FBM_SOURCE_DIR);  // of the code that runs
  std::filesystem::create_directories(out);

  // Table A.
  std::string a_csv = "rom_deg,method,trials,usable_fraction,median_error_mm,median_ci_low,median_ci_high,p95_error_mm,p95_ci_low,p95_ci_high,median_world_error_mm,median_error_usable_mm\n";
  for (std::size_t ri = 0; ri < roms.size(); ++ri) {
    std::vector<EhrigErrors> e(static_cast<std::size_t>(trials));
    fbm::internal::ParallelFor(e.size(), [&](std::size_t b, std::size_t end) {
      for (std::size_t i = b; i < end; ++i) e[i] = EhrigTrial(roms[ri], noise_mm, TrialSeed(seed, ri, i));
    }, 1, static_cast<unsigned>(threads));
    struct Method {
      const char* name;
      double EhrigErrors::*error;
      double EhrigErrors::*world;
      bool EhrigErrors::*usable;
    };
    const Method methods[] = {
        {"score_static_shape", &EhrigErrors::score_static, &EhrigErrors::world_static, &EhrigErrors::usable_static},
        {"score_mean_shape", &EhrigErrors::score_mean, &EhrigErrors::world_mean, &EhrigErrors::usable_mean},
        {"sphere_one_marker", &EhrigErrors::sphere, &EhrigErrors::world_sphere, &EhrigErrors::usable_sphere}};
    for (const Method& method : methods) {
      const std::string name = method.name;
      std::vector<double> err, world, err_usable;
      int usable = 0;
      for (const auto& x : e) {
        err.push_back(x.*(method.error));
        world.push_back(x.*(method.world));
        usable += x.*(method.usable);
        if (x.*(method.usable)) err_usable.push_back(x.*(method.error));
      }
      const auto [mlo, mhi] = QuantileInterval(err, 0.5);
      const auto [plo, phi] = QuantileInterval(err, 0.95);
      char line[512];
      std::snprintf(line, sizeof line, "%g,%s,%d,%.4f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f\n", roms[ri], name.c_str(), trials,
                    static_cast<double>(usable) / trials, Quantile(err, 0.5), mlo, mhi, Quantile(err, 0.95), plo, phi,
                    Quantile(world, 0.5), Quantile(err_usable, 0.5));
      a_csv += line;
      std::printf("A rom %5.1f %-20s median %7.3f mm  p95 %7.3f mm  usable %.3f\n", roms[ri], name.c_str(),
                  Quantile(err, 0.5), Quantile(err, 0.95), static_cast<double>(usable) / trials);
      std::fflush(stdout);
    }
  }
  fbm::WriteFileAtomically(out + "/ehrig_protocol.csv", a_csv);

  // Tables B and C.
  std::string b_csv = "condition,joint,method,statuses,bodies,usable_fraction,median_error_mm,median_ci_low,median_ci_high,p95_error_mm,median_error_usable_mm,median_axis_error_mm,true_hinge,hinge_fraction,median_axis_angle_deg,axis_angle_ci_low,axis_angle_ci_high,p95_axis_angle_deg,median_axis_ci_deg,axis_ci_coverage\n";
  std::string c_csv = "condition,bodies,links,voted_accuracy,voted_ci_low,voted_ci_high,relinked_accuracy,relinked_ci_low,relinked_ci_high,wrong_links,flagged,flagged_no_motion,flagged_and_wrong,wrong_flagged_fraction,flag_precision\n";
  for (int ci = 0; ci < 4; ++ci) {
    const std::string body = ci < 2 ? "human" : "human-dense";
    const int sta = ci % 2;
    const std::string condition = body + (sta ? "_noise0.5_sta10" : "_noise0.5");
    std::vector<BodyOutcome> outcomes(static_cast<std::size_t>(bodies));
    fbm::internal::ParallelFor(outcomes.size(), [&](std::size_t b, std::size_t end) {
      for (std::size_t i = b; i < end; ++i) outcomes[i] = BodyTrial(body, sta != 0, TrialSeed(seed, 100 + static_cast<std::uint64_t>(ci), i));
    }, 1, static_cast<unsigned>(threads));
    std::map<std::string, std::vector<const BodyJointError*>> by_joint;
    std::vector<std::string> order;
    for (const auto& o : outcomes) {
      for (const auto& j : o.joints) {
        if (!by_joint.count(j.joint)) order.push_back(j.joint);
        by_joint[j.joint].push_back(&j);
      }
    }
    for (const std::string& name : order) {
      std::vector<double> err, err_usable, axis, angle, angle_ci;
      int usable = 0, hinge_fits = 0, covered = 0;
      bool true_hinge = false;
      std::string method;
      std::map<std::string, int> statuses;
      for (const BodyJointError* j : by_joint[name]) {
        err.push_back(j->error_mm);
        axis.push_back(j->axis_error_mm);
        usable += j->usable;
        true_hinge = j->true_hinge;
        hinge_fits += j->hinge_fit;
        if (std::isfinite(j->axis_angle_deg)) {
          angle.push_back(j->axis_angle_deg);
          angle_ci.push_back(j->axis_ci_deg);
          covered += j->axis_angle_deg <= j->axis_ci_deg;
        }
        if (j->usable) err_usable.push_back(j->error_mm);
        ++statuses[j->status];
        if (method.find(j->method) == std::string::npos) method += (method.empty() ? "" : "|") + j->method;
      }
      std::string status_text;
      for (const auto& [st, count] : statuses) status_text += (status_text.empty() ? "" : "|") + st + ":" + std::to_string(count);
      const auto [lo, hi] = QuantileInterval(err, 0.5);
      const auto [alo, ahi] = angle.empty() ? std::pair<double, double>(NAN, NAN) : QuantileInterval(angle, 0.5);
      const double n_angle = static_cast<double>(angle.size());
      char line[768];
      std::snprintf(line, sizeof line, "%s,%s,%s,%s,%zu,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%d,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f\n",
                    condition.c_str(), name.c_str(), method.c_str(), status_text.c_str(), err.size(),
                    static_cast<double>(usable) / static_cast<double>(err.size()), Quantile(err, 0.5), lo, hi, Quantile(err, 0.95),
                    Quantile(err_usable, 0.5), Quantile(axis, 0.5), true_hinge ? 1 : 0,
                    static_cast<double>(hinge_fits) / static_cast<double>(err.size()), angle.empty() ? NAN : Quantile(angle, 0.5), alo,
                    ahi, angle.empty() ? NAN : Quantile(angle, 0.95), angle_ci.empty() ? NAN : Quantile(angle_ci, 0.5),
                    angle.empty() ? NAN : covered / n_angle);
      b_csv += line;
      std::printf("B %-27s %-10s %-17s %-24s median %6.2f mm [%6.2f, %6.2f] usable-only %6.2f axis %6.2f mm %6.2f deg\n",
                  condition.c_str(), name.c_str(), method.c_str(), status_text.c_str(), Quantile(err, 0.5), lo, hi,
                  Quantile(err_usable, 0.5), Quantile(axis, 0.5), angle.empty() ? NAN : Quantile(angle, 0.5));
    }
    BodyOutcome sum;
    for (const auto& o : outcomes) {
      sum.links += o.links;
      sum.voted_correct += o.voted_correct;
      sum.relinked_correct += o.relinked_correct;
      sum.wrong += o.wrong;
      sum.flagged += o.flagged;
      sum.flagged_wrong += o.flagged_wrong;
      sum.flagged_no_motion += o.flagged_no_motion;
    }
    const auto [vlo, vhi] = Wilson(sum.voted_correct, sum.links);
    const auto [rlo, rhi] = Wilson(sum.relinked_correct, sum.links);
    char line[512];
    std::snprintf(line, sizeof line, "%s,%d,%d,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%d,%d,%d,%d,%.4f,%.4f\n", condition.c_str(), bodies, sum.links,
                  static_cast<double>(sum.voted_correct) / sum.links, vlo, vhi,
                  static_cast<double>(sum.relinked_correct) / sum.links, rlo, rhi, sum.wrong, sum.flagged, sum.flagged_no_motion,
                  sum.flagged_wrong,
                  sum.wrong > 0 ? static_cast<double>(sum.flagged_wrong) / sum.wrong : NAN,
                  sum.flagged > 0 ? static_cast<double>(sum.flagged_wrong) / sum.flagged : NAN);
    c_csv += line;
    std::printf("C %s: %s", condition.c_str(), line);
    std::fflush(stdout);
  }
  fbm::WriteFileAtomically(out + "/body_joints.csv", b_csv);
  fbm::WriteFileAtomically(out + "/parent_links.csv", c_csv);

  nlohmann::json run = {{"experiment", "02_joint_centres"},
                        {"trials", trials},
                        {"bodies", bodies},
                        {"roms_deg", roms},
                        {"noise_mm", noise_mm},
                        {"seed", seed},
                        {"threads", threads},
                        {"git_revision", revision},
                        {"body_conditions", "<body>_noise0.5: motion rom, 60 s at 100 Hz, noise 0.5 mm; <body>_noise0.5_sta10: "
                                            "the same with sta_mm_per_rad 10 and sta_wobble_mm 2; bodies human and human-dense"}};
  fbm::WriteFileAtomically(out + "/run.json", run.dump(2) + "\n");
  std::printf("wrote %s/ehrig_protocol.csv, body_joints.csv, parent_links.csv, run.json\n", out.c_str());
  return 0;
}
