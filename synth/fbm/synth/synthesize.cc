#include "fbm/synth/synthesize.h"

#include <cmath>
#include <algorithm>
#include <filesystem>
#include <limits>
#include <numbers>
#include <random>

#include "fbm/core/error.h"
#include "fbm/io/capture_io.h"
#include "fbm/io/file.h"
#include "fbm/io/internal/text.h"
#include "fbm/synth/kinematics.h"

namespace fbm::synth {

void SegmentPoseTable::Set(int frame, int segment, const Eigen::Isometry3d& world_from_segment) {
  FBM_CHECK(world_from_segment.matrix().row(3) == Eigen::RowVector4d(0, 0, 0, 1));
  top_rows_[Index(frame, segment)] = world_from_segment.matrix().topRows<3>();
}
namespace {

constexpr double kPi = std::numbers::pi;

// Independent streams per purpose, derived from (seed, stream).
enum Stream : std::uint64_t { kAnthropometry = 1, kMotion, kNoise, kBreathing, kSta, kOcclusion, kSwaps, kGhosts };

std::mt19937_64 StreamRng(std::uint64_t seed, Stream stream) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(stream)};
  return std::mt19937_64(seq);
}

Eigen::Vector3d RandomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  Eigen::Vector3d v(n(rng), n(rng), n(rng));
  return v.normalized();
}

}  // namespace

bool ArtefactOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* what) {
    *error = what;
    return false;
  };
  if (!(noise_mm >= 0) || !(noise_correlation_s >= 0)) return fail("noise and its correlation time must be >= 0");
  if (!(breathing_mm >= 0) || !(breathing_hz > 0)) return fail("breathing amplitude >= 0 and rate > 0 are required");
  if (!(sta_mm_per_rad >= 0) || !(sta_wobble_mm >= 0)) return fail("soft-tissue artefact parameters must be >= 0");
  if (!(occluded_fraction >= 0 && occluded_fraction <= 0.9)) return fail("the occluded fraction must be in [0, 0.9]");
  if (!(mean_gap_frames >= 1)) return fail("the mean gap must be at least 1 frame");
  if (dropout_markers < 0 || swaps < 0 || ghosts < 0) return fail("dropouts, swaps and ghosts must be >= 0");
  return true;
}

bool SynthOptions::IsValid(std::string* error) const {
  return motion.IsValid(error) && artefacts.IsValid(error);
}

nlohmann::json SynthOptions::ToJson() const {
  const ArtefactOptions& a = artefacts;
  return {{"body", body},
          {"chain_segments", chain_segments},
          {"chain_markers", chain_markers},
          {"perturb_anthropometry", perturb_anthropometry},
          {"length_variation", anthropometry.length_variation},
          {"offset_variation_mm", anthropometry.offset_variation_mm},
          {"motion", std::string(MotionName(motion.type))},
          {"seconds", motion.seconds},
          {"rate_hz", motion.rate_hz},
          {"amplitude_scale", motion.amplitude_scale},
          {"still_seconds", motion.still_seconds},
          {"stride_hz", motion.stride_hz},
          {"speed_mm_per_s", motion.speed_mm_per_s},
          {"posture", std::string(PostureName(motion.posture))},
          {"floor_contact", motion.floor_contact},
          {"floor_clearance_mm", motion.floor_clearance_mm},
          {"noise_mm", a.noise_mm},
          {"noise_correlation_s", a.noise_correlation_s},
          {"breathing_mm", a.breathing_mm},
          {"breathing_hz", a.breathing_hz},
          {"sta_mm_per_rad", a.sta_mm_per_rad},
          {"sta_wobble_mm", a.sta_wobble_mm},
          {"occluded_fraction", a.occluded_fraction},
          {"mean_gap_frames", a.mean_gap_frames},
          {"dropout_markers", a.dropout_markers},
          {"swaps", a.swaps},
          {"ghosts", a.ghosts},
          {"seed", seed}};
}

Body NominalBody(const SynthOptions& o) {
  return o.body == "chain" ? BuiltinBody("chain", o.chain_segments, o.chain_markers) : LoadBody(o.body);
}

SynthResult Synthesize(const SynthOptions& o) {
  std::string error;
  if (!o.IsValid(&error)) throw Error("synth: " + error);
  SynthResult r;
  Body body = NominalBody(o);
  if (o.perturb_anthropometry) {
    auto rng = StreamRng(o.seed, kAnthropometry);
    body = PerturbBody(body, o.anthropometry, rng());
  }
  r.body = body;
  auto motion_rng = StreamRng(o.seed, kMotion);
  std::vector<Pose> poses = GenerateMotion(body, o.motion, motion_rng);
  const int nf = static_cast<int>(poses.size());
  const int nb = static_cast<int>(body.markers.size());
  const int ns = static_cast<int>(body.segments.size());
  const ArtefactOptions& a = o.artefacts;
  const double dt = 1.0 / o.motion.rate_hz;

  // Truth: structure and per-frame kinematics.
  Truth& truth = r.truth;
  for (const auto& m : body.markers) {
    truth.structure.marker_labels.push_back(m.name);
    truth.structure.marker_segment.push_back(m.segment);
  }
  for (const auto& s : body.segments) {
    truth.structure.segment_names.push_back(s.name);
    truth.anatomical_parent.push_back(s.parent);
  }
  truth.anatomical_root = 0;
  truth.structure.segment_parent = RerootTree(truth.anatomical_parent, body.head);
  truth.structure.root_segment = body.head;
  truth.world_from_segment.Resize(nf, ns);
  truth.joint_angle_rad.assign(ns, std::vector<double>(nf, 0.0));

  // Per-marker artefact parameters.
  auto sta_rng = StreamRng(o.seed, kSta);
  std::vector<Eigen::Vector3d> sta_direction(nb);
  std::vector<std::array<double, 6>> wobble(nb);  // frequency and phase per axis
  std::uniform_real_distribution<double> wf(0.5, 2.0), wp(0, 2 * kPi);
  for (int m = 0; m < nb; ++m) {
    sta_direction[m] = RandomUnit(sta_rng);
    for (int k = 0; k < 3; ++k) wobble[m][2 * k] = wf(sta_rng), wobble[m][2 * k + 1] = wp(sta_rng);
  }
  auto breathing_rng = StreamRng(o.seed, kBreathing);
  const double breathing_phase = std::uniform_real_distribution<double>(0, 2 * kPi)(breathing_rng);

  // The segments' poses, frame by frame (the truth); the markers are placed from them below, one
  // marker at a time, so that no double-precision copy of the capture is held.
  const Eigen::Matrix3d posture = PostureRotation(o.motion.posture);
  for (int f = 0; f < nf; ++f) {
    auto w = ForwardKinematics(body, poses[f]);
    for (auto& x : w) x.prerotate(posture);
    if (o.motion.floor_contact && nb > 0) {
      double lowest = std::numeric_limits<double>::infinity();
      for (const Marker& mk : body.markers) lowest = std::min(lowest, (w[mk.segment] * mk.offset_in_segment_mm).z());
      for (auto& x : w) x.pretranslate(Eigen::Vector3d(0, 0, o.motion.floor_clearance_mm - lowest));
    }
    for (int s = 0; s < ns; ++s) truth.world_from_segment.Set(f, s, w[s]);
    for (int s = 0; s < ns; ++s) truth.joint_angle_rad[s][f] = JointAngleFromRest(body.segments[s].joint, poses[f].angles_rad[s]);
  }
  std::vector<Pose>().swap(poses);  // the joint angles of every frame: not needed past here
  // Where marker m is in frame f without noise: its offset in its segment, moved by soft tissue
  // and breathing.
  auto clean_position = [&](int m, int f) -> Eigen::Vector3d {
    const double t = f * dt;
    const Marker& mk = body.markers[m];
    const Segment& seg = body.segments[mk.segment];
    Eigen::Vector3d offset = mk.offset_in_segment_mm;
    if (seg.sta && (a.sta_mm_per_rad > 0 || a.sta_wobble_mm > 0)) {
      offset += a.sta_mm_per_rad * truth.joint_angle_rad[mk.segment][f] * sta_direction[m];
      for (int k = 0; k < 3; ++k) offset[k] += a.sta_wobble_mm * std::sin(2 * kPi * wobble[m][2 * k] * t + wobble[m][2 * k + 1]);
    }
    if (seg.chest && a.breathing_mm > 0) {
      const double share = mk.offset_in_segment_mm.x() > 0 ? 1.0 : 0.1;  // anterior chest wall, or back
      offset.x() += share * a.breathing_mm * std::sin(2 * kPi * a.breathing_hz * t + breathing_phase);
    }
    return truth.world_from_segment(f, mk.segment) * offset;
  };

  // The capture: each marker's positions with noise (white or AR(1)), in the noise stream's
  // order (marker by marker).
  const int total = nb + a.ghosts;
  Capture& cap = r.capture;
  cap.rate_hz = o.motion.rate_hz;
  cap.first_frame = 1;
  cap.source.format = "synthetic";
  cap.source.path = body.name + "_" + std::string(MotionName(o.motion.type));
  cap.points = Trajectories(total, nf);
  {
    auto rng = StreamRng(o.seed, kNoise);
    std::normal_distribution<double> n;
    const double rho = a.noise_correlation_s > 0 ? std::exp(-dt / a.noise_correlation_s) : 0.0;
    const double innovation = std::sqrt(1 - rho * rho);
    for (int m = 0; m < nb; ++m) {
      Eigen::Vector3d e = Eigen::Vector3d::Zero();
      if (a.noise_mm > 0) e = Eigen::Vector3d(n(rng), n(rng), n(rng));
      for (int f = 0; f < nf; ++f) {
        Eigen::Vector3d p = clean_position(m, f);
        if (a.noise_mm > 0) {
          if (f > 0) e = rho * e + innovation * Eigen::Vector3d(n(rng), n(rng), n(rng));
          p += a.noise_mm * e;
        }
        cap.points.SetPosition(m, f, p);
      }
    }
  }

  // Label swaps.
  if (a.swaps > 0 && nb >= 2) {
    auto rng = StreamRng(o.seed, kSwaps);
    std::uniform_int_distribution<int> marker(0, nb - 1), start(0, std::max(0, nf - 1));
    std::uniform_real_distribution<double> length(0.2, 1.0);
    for (int k = 0; k < a.swaps; ++k) {
      LabelSwap s;
      s.marker_a = marker(rng);
      do {
        s.marker_b = marker(rng);
      } while (s.marker_b == s.marker_a);
      s.first_frame = start(rng);
      s.last_frame = std::min(nf - 1, s.first_frame + static_cast<int>(length(rng) * o.motion.rate_hz));
      for (int f = s.first_frame; f <= s.last_frame; ++f) {
        const Eigen::Vector3d pa = cap.points.Position(s.marker_a, f);
        cap.points.SetPosition(s.marker_a, f, cap.points.Position(s.marker_b, f));
        cap.points.SetPosition(s.marker_b, f, pa);
      }
      truth.swaps.push_back(s);
    }
  }

  // Ghost markers: short stretches near the body's centroid (from the body markers as written).
  auto ghost_rng = StreamRng(o.seed, kGhosts);
  for (int g = 0; g < a.ghosts; ++g) {
    std::normal_distribution<double> n(0, 300.0);
    std::uniform_int_distribution<int> start(0, std::max(0, nf - 1));
    std::uniform_int_distribution<int> length(5, 50);
    for (int f = 0; f < nf; ++f) cap.points.SetMissing(nb + g, f);
    for (int stretch = 0; stretch < 5; ++stretch) {
      const int s0 = start(ghost_rng), len = length(ghost_rng);
      Eigen::Vector3d p(n(ghost_rng), n(ghost_rng), n(ghost_rng));
      for (int f = s0; f < std::min(nf, s0 + len); ++f) {
        Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
        for (int m = 0; m < nb; ++m) centroid += cap.points.Position(m, f);
        cap.points.SetPosition(nb + g, f, centroid / std::max(1, nb) + p);
      }
    }
    truth.structure.marker_labels.push_back("GHOST" + std::to_string(g + 1));
    truth.structure.marker_segment.push_back(-1);
  }
  cap.labels = truth.structure.marker_labels;  // the body's markers, then the ghosts
  auto occ_rng = StreamRng(o.seed, kOcclusion);
  if (a.occluded_fraction > 0) {
    const double p_off = 1.0 / a.mean_gap_frames;
    const double p_on = std::min(1.0, a.occluded_fraction / (a.mean_gap_frames * (1 - a.occluded_fraction)));
    std::uniform_real_distribution<double> u(0, 1);
    for (int m = 0; m < nb; ++m) {
      bool occluded = u(occ_rng) < a.occluded_fraction;
      for (int f = 0; f < nf; ++f) {
        if (occluded) cap.points.SetMissing(m, f);
        occluded = occluded ? u(occ_rng) >= p_off : u(occ_rng) < p_on;
      }
    }
  }
  if (a.dropout_markers > 0) {
    std::vector<int> order(nb);
    for (int m = 0; m < nb; ++m) order[m] = m;
    std::shuffle(order.begin(), order.end(), occ_rng);
    for (int k = 0; k < std::min(a.dropout_markers, nb); ++k) {
      for (int f = 0; f < nf; ++f) cap.points.SetMissing(order[k], f);
    }
  }
  truth.parameters = o.ToJson();
  return r;
}

nlohmann::json TruthToJson(const SynthResult& r, const std::string& capture_name) {
  const Truth& t = r.truth;
  const ReferenceStructure& s = t.structure;
  nlohmann::json markers = nlohmann::json::array(), segments = nlohmann::json::array(), swaps = nlohmann::json::array();
  for (std::size_t m = 0; m < s.marker_labels.size(); ++m) {
    const int seg = s.marker_segment[m];
    markers.push_back({{"label", s.marker_labels[m]},
                       {"segment", seg < 0 ? nlohmann::json(nullptr) : nlohmann::json(s.segment_names[seg])},
                       {"valid_frames", r.capture.points.NumValid(static_cast<int>(m))}});
  }
  auto name_or_null = [&](int i) { return i < 0 ? nlohmann::json(nullptr) : nlohmann::json(s.segment_names[i]); };
  for (std::size_t g = 0; g < s.segment_names.size(); ++g) {
    const Segment& seg = r.body.segments[g];
    segments.push_back({{"name", s.segment_names[g]},
                        {"parent", name_or_null(t.anatomical_parent[g])},
                        {"fbm_parent", name_or_null(s.segment_parent[g])},
                        {"joint_in_parent_mm", {seg.joint_in_parent_mm.x(), seg.joint_in_parent_mm.y(), seg.joint_in_parent_mm.z()}}});
  }
  for (const auto& w : t.swaps) {
    swaps.push_back({{"a", s.marker_labels[w.marker_a]}, {"b", s.marker_labels[w.marker_b]},
                     {"first_frame", w.first_frame}, {"last_frame", w.last_frame}});
  }
  const double samples = static_cast<double>(r.capture.NumMarkers()) * r.capture.NumFrames();
  return {{"schema", "fbm-truth"},
          {"schema_version", 1},
          {"capture", {{"name", capture_name}, {"frames", r.capture.NumFrames()}, {"rate_hz", r.capture.rate_hz},
                       {"first_frame", r.capture.first_frame},
                       {"valid_fraction", samples > 0 ? r.capture.points.NumValidSamples() / samples : 0.0}}},
          {"body", r.body.name},
          {"anatomical_root", s.segment_names[t.anatomical_root]},
          {"fbm_root", s.segment_names[s.root_segment]},
          {"markers", markers},
          {"segments", segments},
          {"swaps", swaps},
          {"files", {{"joint_centres", "joint_centres.csv"}, {"segment_poses", "segment_poses.csv"}}},
          {"parameters", t.parameters}};
}

std::vector<std::string> WriteSynthOutput(const SynthResult& r, const std::string& dir, const std::string& name) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error(dir + ": cannot create the folder: " + ec.message());
  const std::string c3d = dir + "/" + name + ".c3d", trc = dir + "/" + name + ".trc";
  // Each file is written piece by piece (a 1 000 x 100 000 capture is 1.2 GB as float: its
  // files are not built in memory beside it).
  WriteCapture(r.capture, c3d);
  WriteCapture(r.capture, trc);
  WriteFileAtomically(dir + "/truth.json", TruthToJson(r, name).dump(2) + "\n");
  // Joint centres: the origin of every non-root segment, world mm, per frame; and every
  // segment's pose. Both written a frame at a time through a buffer of about 1 MiB.
  const auto& s = r.truth.structure;
  const int ns = static_cast<int>(s.segment_names.size());
  AtomicFileWriter jc_file(dir + "/joint_centres.csv"), poses_file(dir + "/segment_poses.csv");
  std::string jc = "frame";
  for (int g = 1; g < ns; ++g) jc += "," + s.segment_names[g] + "_X," + s.segment_names[g] + "_Y," + s.segment_names[g] + "_Z";
  jc += '\n';
  std::string poses = "frame";
  for (int g = 0; g < ns; ++g) {
    for (const char* c : {"_qw", "_qx", "_qy", "_qz", "_tx", "_ty", "_tz"}) poses += "," + s.segment_names[g] + c;
  }
  poses += '\n';
  constexpr std::size_t kPiece = std::size_t{1} << 20;
  std::vector<Eigen::Isometry3d> w(static_cast<std::size_t>(ns));
  for (int f = 0; f < r.truth.world_from_segment.NumFrames(); ++f) {
    for (int g = 0; g < ns; ++g) w[static_cast<std::size_t>(g)] = r.truth.world_from_segment(f, g);
    jc += std::to_string(f + 1);
    for (int g = 1; g < ns; ++g) {
      for (int c = 0; c < 3; ++c) {
        jc += ',';
        internal::AppendNumber(&jc, w[g].translation()[c], 4);
      }
    }
    jc += '\n';
    poses += std::to_string(f + 1);
    for (int g = 0; g < ns; ++g) {
      const Eigen::Quaterniond q(w[g].linear());
      for (double v : {q.w(), q.x(), q.y(), q.z()}) {
        poses += ',';
        internal::AppendNumber(&poses, v, 8);
      }
      for (int c = 0; c < 3; ++c) {
        poses += ',';
        internal::AppendNumber(&poses, w[g].translation()[c], 4);
      }
    }
    poses += '\n';
    if (jc.size() >= kPiece) jc_file.Write(jc), jc.clear();
    if (poses.size() >= kPiece) poses_file.Write(poses), poses.clear();
  }
  jc_file.Write(jc);
  poses_file.Write(poses);
  jc_file.Commit();
  poses_file.Commit();
  return {c3d, trc};
}

}  // namespace fbm::synth
