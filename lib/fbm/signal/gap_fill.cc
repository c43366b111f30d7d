// Gap filling from the FBM (gap_fill.h).
#include "fbm/signal/gap_fill.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "fbm/core/error.h"
#include "fbm/stats/rigid_fit.h"

namespace fbm {
namespace {

// A point that rides on a group's segment: one of its markers, or a joint centre carried by the
// pose of the link's other group.
struct Track {
  int marker = -1;  // >= 0: a marker of the group
  std::vector<Eigen::Vector3d> world;  // joint centres only
  std::vector<char> valid;
};

bool Seen(const Trajectories& t, const Track& k, int f) {
  return k.marker >= 0 ? t.IsValid(k.marker, f) : k.valid[static_cast<std::size_t>(f)] != 0;
}

Eigen::Vector3d At(const Trajectories& t, const Track& k, int f) {
  return k.marker >= 0 ? t.Position(k.marker, f) : k.world[static_cast<std::size_t>(f)];
}

// Joint centres that ride on group g, each from the other group's pose.
std::vector<Track> JointTracks(const ModelJoints& joints, int g, int frames) {
  std::vector<Track> out;
  for (const GroupLink& l : joints.links) {
    if (l.parent < 0 || !l.joint.IsUsable() || (l.group != g && l.parent != g)) continue;
    const int other = l.group == g ? l.parent : l.group;
    const Eigen::Vector3d centre = l.group == g ? l.joint.centre_in_parent : l.joint.centre_in_child;
    const SegmentPoses& pose = joints.poses[static_cast<std::size_t>(other)];
    if (!centre.allFinite() || !pose.IsUsable()) continue;
    Track k;
    k.world.assign(static_cast<std::size_t>(frames), Eigen::Vector3d::Zero());
    k.valid.assign(static_cast<std::size_t>(frames), 0);
    for (int f = 0; f < frames; ++f) {
      if (!pose.valid[static_cast<std::size_t>(f)]) continue;
      k.world[static_cast<std::size_t>(f)] = pose.world_from_segment[static_cast<std::size_t>(f)] * centre;
      k.valid[static_cast<std::size_t>(f)] = 1;
    }
    out.push_back(std::move(k));
  }
  return out;
}

// Positions beyond this are not data (Trajectories stores floats).
constexpr double kMaxMm = 1e9;

}  // namespace

bool GapFillOptions::IsValid(std::string* error) const {
  if (min_donors < 3) return *error = "fill: min_donors must be >= 3", false;
  if (!(min_spread_mm >= 0)) return *error = "fill: min_spread_mm must be >= 0", false;
  if (reference_frames < 1) return *error = "fill: reference_frames must be >= 1", false;
  if (max_reference_distance_frames < 0) return *error = "fill: max_reference_distance_frames must be >= 0", false;
  if (!(max_gap_seconds >= 0) || !std::isfinite(max_gap_seconds)) return *error = "fill: max_gap_seconds must be >= 0", false;
  if (max_interpolation_frames < 0) return *error = "fill: max_interpolation_frames must be >= 0", false;
  return true;
}

const char* FillMethodName(FillMethod m) {
  switch (m) {
    case FillMethod::kMeasured: return "measured";
    case FillMethod::kRigid: return "rigid";
    case FillMethod::kJoint: return "joint";
    case FillMethod::kInterpolated: return "interpolated";
    case FillMethod::kMissing: return "missing";
  }
  return "?";
}

GapFillResult FillGaps(const GapFillOptions& o, const Trajectories& points, const FbmModel& model, const ModelJoints* joints,
                       double rate_hz) {
  std::string error;
  if (!o.IsValid(&error)) throw Error(error);
  FBM_CHECK(static_cast<std::size_t>(points.NumMarkers()) == model.markers.size());
  FBM_CHECK(rate_hz > 0);
  const int M = points.NumMarkers(), N = points.NumFrames();
  GapFillResult r;
  r.filled = points;
  r.method.assign(static_cast<std::size_t>(M) * static_cast<std::size_t>(N), FillMethod::kMeasured);
  r.markers.assign(static_cast<std::size_t>(M), MarkerFill{});
  const auto method = [&](int m, int f) -> FillMethod& {
    return r.method[static_cast<std::size_t>(m) * static_cast<std::size_t>(N) + static_cast<std::size_t>(f)];
  };
  const long max_gap = o.max_gap_seconds > 0 ? std::lround(o.max_gap_seconds * rate_hz) : static_cast<long>(N);

  // Gaps: runs of missing frames, per marker; those within the limit may be filled.
  std::vector<std::vector<std::pair<int, int>>> gaps(static_cast<std::size_t>(M));
  for (int m = 0; m < M; ++m) {
    MarkerFill& s = r.markers[static_cast<std::size_t>(m)];
    for (int f = 0; f < N;) {
      if (points.IsValid(m, f)) {
        ++f;
        continue;
      }
      int e = f;
      while (e + 1 < N && !points.IsValid(m, e + 1)) ++e;
      ++s.gaps;
      s.missing_frames += e - f + 1;
      for (int k = f; k <= e; ++k) method(m, k) = FillMethod::kMissing;
      if (e - f + 1 <= max_gap) gaps[static_cast<std::size_t>(m)].emplace_back(f, e);
      f = e + 1;
    }
  }

  // Rigid fills, group by group, from the measured points only (a filled marker is no donor).
  for (const FbmGroup& g : model.groups) {
    std::vector<Track> tracks;
    for (int m : g.markers) tracks.push_back(Track{m, {}, {}});
    const std::size_t num_markers = tracks.size();
    if (o.use_joints && joints != nullptr && static_cast<std::size_t>(g.id) < joints->poses.size()) {
      for (Track& k : JointTracks(*joints, g.id, N)) tracks.push_back(std::move(k));
    }
    for (int m : g.markers) {
      for (const auto& gap : gaps[static_cast<std::size_t>(m)]) {
        const int a = gap.first, b = gap.second;  // not a structured binding: the lambdas below capture them
        // Reference frames per donor set (most frames of a gap share one).
        struct References {
          std::vector<int> before, after;
        };
        std::map<std::vector<int>, References> cache;
        const auto references = [&](const std::vector<int>& donors) -> const References& {
          auto it = cache.find(donors);
          if (it != cache.end()) return it->second;
          References refs;
          const auto usable = [&](int f) {
            if (!points.IsValid(m, f)) return false;
            for (int d : donors) {
              if (!Seen(points, tracks[static_cast<std::size_t>(d)], f)) return false;
            }
            return true;
          };
          const int reach = o.max_reference_distance_frames > 0 ? o.max_reference_distance_frames : N;
          for (int f = a - 1; f >= 0 && a - f <= reach && static_cast<int>(refs.before.size()) < o.reference_frames; --f) {
            if (usable(f)) refs.before.push_back(f);
          }
          for (int f = b + 1; f < N && f - b <= reach && static_cast<int>(refs.after.size()) < o.reference_frames; ++f) {
            if (usable(f)) refs.after.push_back(f);
          }
          return cache.emplace(donors, std::move(refs)).first->second;
        };
        for (int f = a; f <= b; ++f) {
          std::vector<int> donors;
          for (std::size_t d = 0; d < tracks.size(); ++d) {
            if (tracks[d].marker != m && Seen(points, tracks[d], f)) donors.push_back(static_cast<int>(d));
          }
          if (static_cast<int>(donors.size()) < o.min_donors) continue;
          const References& refs = references(donors);
          Eigen::Matrix3Xd now(3, static_cast<Eigen::Index>(donors.size()));
          for (std::size_t d = 0; d < donors.size(); ++d) now.col(static_cast<Eigen::Index>(d)) = At(points, tracks[static_cast<std::size_t>(donors[d])], f);
          const auto side = [&](const std::vector<int>& frames, Eigen::Vector3d* mean) {
            Eigen::Vector3d sum = Eigen::Vector3d::Zero();
            int n = 0;
            Eigen::Matrix3Xd then(3, now.cols());
            for (int ref : frames) {
              for (std::size_t d = 0; d < donors.size(); ++d) then.col(static_cast<Eigen::Index>(d)) = At(points, tracks[static_cast<std::size_t>(donors[d])], ref);
              const RigidFit fit = FitRigidTransform(then, now, o.min_spread_mm);
              if (!fit.ok) continue;
              sum += fit.b_from_a * points.Position(m, ref);
              ++n;
            }
            if (n > 0) *mean = sum / n;
            return n > 0;
          };
          Eigen::Vector3d before, after;
          const bool has_before = side(refs.before, &before), has_after = side(refs.after, &after);
          if (!has_before && !has_after) continue;
          Eigen::Vector3d x;
          if (has_before && has_after) {
            const double w = static_cast<double>(f - a + 1) / static_cast<double>(b - a + 2);
            x = (1.0 - w) * before + w * after;
          } else {
            x = has_before ? before : after;
          }
          if (!x.allFinite() || x.cwiseAbs().maxCoeff() > kMaxMm) continue;
          r.filled.SetPosition(m, f, x);
          bool joint = false;
          for (int d : donors) joint |= static_cast<std::size_t>(d) >= num_markers;
          method(m, f) = joint ? FillMethod::kJoint : FillMethod::kRigid;
        }
      }
    }
  }

  // Short runs still missing inside a fillable gap: cubic Hermite between the samples around them.
  if (o.max_interpolation_frames > 0) {
    for (int m = 0; m < M; ++m) {
      for (const auto& [a, b] : gaps[static_cast<std::size_t>(m)]) {
        for (int f = a; f <= b;) {
          if (r.filled.IsValid(m, f)) {
            ++f;
            continue;
          }
          int e = f;
          while (e + 1 <= b && !r.filled.IsValid(m, e + 1)) ++e;
          const int length = e - f + 1;
          if (length <= o.max_interpolation_frames && f > 0 && e + 1 < N) {
            const Eigen::Vector3d p0 = r.filled.Position(m, f - 1), p1 = r.filled.Position(m, e + 1);
            const double span = length + 1;  // frames from p0 to p1
            // End slopes (per frame) from the two samples on each side, else the chord's.
            const Eigen::Vector3d chord = (p1 - p0) / span;
            const Eigen::Vector3d v0 = f >= 2 && r.filled.IsValid(m, f - 2) ? Eigen::Vector3d(p0 - r.filled.Position(m, f - 2)) : chord;
            const Eigen::Vector3d v1 = e + 2 < N && r.filled.IsValid(m, e + 2) ? Eigen::Vector3d(r.filled.Position(m, e + 2) - p1) : chord;
            for (int k = f; k <= e; ++k) {
              const double t = (k - f + 1) / span, t2 = t * t, t3 = t2 * t;
              const Eigen::Vector3d x = (2 * t3 - 3 * t2 + 1) * p0 + (t3 - 2 * t2 + t) * span * v0 + (-2 * t3 + 3 * t2) * p1 +
                                        (t3 - t2) * span * v1;
              if (!x.allFinite() || x.cwiseAbs().maxCoeff() > kMaxMm) continue;
              r.filled.SetPosition(m, k, x);
              method(m, k) = FillMethod::kInterpolated;
            }
          }
          f = e + 1;
        }
      }
    }
  }

  for (int m = 0; m < M; ++m) {
    MarkerFill& s = r.markers[static_cast<std::size_t>(m)];
    for (int f = 0; f < N; ++f) {
      switch (method(m, f)) {
        case FillMethod::kRigid: ++s.rigid; break;
        case FillMethod::kJoint: ++s.joint; break;
        case FillMethod::kInterpolated: ++s.interpolated; break;
        case FillMethod::kMissing: ++s.left; break;
        case FillMethod::kMeasured: break;
      }
    }
  }
  return r;
}

}  // namespace fbm
