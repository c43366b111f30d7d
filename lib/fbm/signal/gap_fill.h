#pragma once
// Gap filling from the FBM (issue 15, part 1): a marker that is not seen is put where its group
// carries it.
//
// For a gap of marker m (a run of frames where m is missing) in group G, frame f of the gap:
//   rigid   the donors are G's other markers seen at f, plus, with joints, the joint centres of
//           G's links carried by the other group of the link (its pose, from its own markers):
//           points that ride on G's segment and were measured without m. With at least
//           `min_donors` donors, not collinear, m's place is taken from reference frames where m
//           and the same donors are all seen: the `reference_frames` nearest before the gap and
//           after it; each carries m by the Kabsch fit of the donors from that frame onto frame
//           f. The estimates of each side are averaged, and the two sides blended linearly
//           across the gap (weight of the side after the gap = (f - first + 1) / (length + 1)),
//           so the fill meets the measured trajectory at both ends; one side at the capture's
//           first or last frames.
//           "joint" when a joint centre was among the donors, "rigid" when only markers.
//   interpolated  the frames still missing in a run of at most `max_interpolation_frames`
//           between seen (or filled) samples: a cubic Hermite curve whose end slopes are the
//           differences of the two samples on each side (the chord's where only one is seen).
// Never invented: gaps longer than `max_gap_seconds` stay gaps (whole), and so does every frame
// without donors (or without reference frames) that the interpolation rule does not cover.
#include <cstdint>
#include <string>
#include <vector>

#include "fbm/core/fbm_model.h"
#include "fbm/core/trajectories.h"
#include "fbm/joints/model_joints.h"

namespace fbm {

struct GapFillOptions {
  // Donors a rigid fill needs: 3 fix a rotation. >= 3.
  int min_donors = 3;
  // Spread of the donors off a line below which they do not fix a rotation, mm (rigid_fit.h).
  double min_spread_mm = 5.0;
  // Reference frames on each side of a gap. 10 at 100 Hz: 0.1 s, enough to average the noise of
  // one frame's shape without reaching into other poses. >= 1.
  int reference_frames = 10;
  // How far from the gap a reference frame may be, frames (0: anywhere in the capture).
  int max_reference_distance_frames = 0;
  // Gaps longer than this stay gaps, s; 0: no limit. 3 s: the longest gap experiment 06 measured.
  double max_gap_seconds = 3.0;
  // Runs without donors up to this long are interpolated; 0: never. 10 frames (0.1 s at 100 Hz):
  // a cubic across more than that guesses the motion.
  int max_interpolation_frames = 10;
  // Joint centres (from `joints`, carried by the other group of each link) as donors.
  bool use_joints = true;
  bool IsValid(std::string* error) const;
};

enum class FillMethod : std::uint8_t { kMeasured = 0, kRigid = 1, kJoint = 2, kInterpolated = 3, kMissing = 4 };
const char* FillMethodName(FillMethod method);

struct MarkerFill {
  int gaps = 0;            // runs of missing frames before the fill
  int missing_frames = 0;  // before the fill
  int rigid = 0, joint = 0, interpolated = 0;  // frames filled by each method
  int left = 0;            // frames still missing
};

struct GapFillResult {
  Trajectories filled;               // the input with the filled samples valid
  std::vector<FillMethod> method;    // per marker and frame, marker-major (marker * frames + frame)
  std::vector<MarkerFill> markers;   // per marker
  FillMethod MethodAt(int marker, int frame) const {
    return method[static_cast<std::size_t>(marker) * static_cast<std::size_t>(filled.NumFrames()) + static_cast<std::size_t>(frame)];
  }
};

// `points` in the model's marker order (model.markers); `joints` from FitModelJoints on the same
// points and model, or null (no joint donors). rate_hz > 0 for the gap limit.
GapFillResult FillGaps(const GapFillOptions& options, const Trajectories& points, const FbmModel& model,
                       const ModelJoints* joints, double rate_hz);

}  // namespace fbm
