#pragma once
// Artefact detection from the FBM (issue 15, part 2): where a marker stops riding with its group.
//
// Evidence. A group's markers keep their distances to each other. For marker m and each group
// mate j (at most `max_mates`, the ones whose distance to m varies least), the distance d_mj(t)
// over the frames both are seen has a usual value (its median) and a usual spread (at least
// `min_spread_mm`): soft tissue and noise set that spread,
// per pair, from the capture itself (1.4826 x the median absolute deviation, a normal's sd, which
// events covering up to half of the capture do not move; the interdecile range, tried, follows
// soft tissue's heavier tails but is moved by a marker that is off for a tenth of the capture,
// and it lost most slides in experiment 07). z_mj(t) = |d_mj(t) - median| / spread. A marker's
// deviation at frame t combines its mates so that one bad mate does not condemn it: the median
// over three or more mates seen, the smaller of two, the one of one (a pair: both markers look
// alike, see below). Distances see a displacement only along the directions to the mates: one at
// right angles to most of them shows little (experiment 07's random directions include such).
// Tried and dropped: judging markers of four mates or more in 3-D (the Kabsch fit of the mates
// carrying the marker's place, made robust by leaving one mate out): a mate that is off moves
// every other marker's predicted place, and the leave-one-out fits of three noisy mates gave the
// rest 8-sd tails on a clean capture. Marker m is off its group at t when its z exceeds
// `z_limit` and its deviation in mm exceeds `min_deviation_mm` (so that a capture with little
// noise does not flag sub-millimetre wobble). A run of off frames starts there and goes on while the marker stays
// beyond half of both limits (hysteresis, so that an event near the limits is one run); runs
// separated by at most `merge_frames` (seen or not) are one run.
//
// Findings, per run of marker m over frames [a, b]:
//   swap   another marker n has a run overlapping it by at least half of their union, and in at
//          least `swap_share` of the common frames m's position fits n's place (its distances
//          to n's mates, m left out, within z_limit) and n's fits m's: the labels exchanged.
//          A marker n without mates cannot be judged itself: a swap with it when m has three
//          mates or more (its place is a point), the run is longer than a spike, and n fits m's
//          place in swap_share of the run's frames and not around the run (twice its length,
//          plus 10 frames, either side). A swapped marker's pair mate (its only mate) is off
//          with it; its runs there belong to the swap.
//   spike  at most `spike_max_frames` long. Also found by a local test where soft tissue makes
//          the usual spread wide: each mate distance against the line through the medians of the
//          windows [t - 4S, t - S - 1] and [t + S + 1, t + 4S] (S = spike_max_frames), which
//          follows slow motion and leaves a spike out, with the robust sd of those departures
//          (none where the two windows differ by more than the departure: a step, not a spike);
//          combined over mates as above, a run of at most S frames beyond both limits. (The
//          marker's 3-D offset from each mate instead of the distance sees any direction, but a
//          segment turning within the window curves it: experiment 07, 65-140 false findings per
//          minute on the humans; dropped.)
//   jump   longer, and the deviation steps at the run's start or end: within `step_frames` it
//          changes by at least `step_share` of the run's median deviation (a ghost taken over,
//          a marker reattached elsewhere).
//   slide  longer, without such a step: the marker drifts off its group (fell off, skin motion
//          beyond what the rest of the capture shows).
// Each finding names its markers, frames (0-based, inclusive), group, and the evidence: the
// largest and median deviation (mm), the largest z, the mates used. A marker of a pair (one mate)
// cannot be told from its mate by distances; both are named ("pair" in the evidence), with the one
// whose acceleration jumps more at the run's start first. Markers without a mate (alone in their
// group, unassigned, or never seen together with one for 10 frames) are listed as unchecked.
#include <string>
#include <vector>

#include "fbm/core/fbm_model.h"
#include "fbm/core/trajectories.h"

namespace fbm {

struct ArtefactCheckOptions {
  // Robust sd units a marker's distances to its mates must leave their usual values by. 8: far in
  // the tail of any noise, while a swap or a ghost moves a marker by tens of its spread.
  double z_limit = 8.0;
  // ... and mm; 5: above noise and the wobble of skin, below any swap between body parts.
  double min_deviation_mm = 5.0;
  double min_spread_mm = 0.5;  // floor of a pair's usual spread, mm
  int max_mates = 8;
  int merge_frames = 2;
  int spike_max_frames = 5;  // at 100 Hz 0.05 s: one bad reconstruction, not a motion
  double swap_share = 0.5;
  int step_frames = 2;
  double step_share = 0.5;
  bool IsValid(std::string* error) const;
  nlohmann::json ToJson() const;
};

enum class ArtefactKind { kSwap, kJump, kSlide, kSpike };
const char* ArtefactKindName(ArtefactKind kind);

struct ArtefactFinding {
  ArtefactKind kind = ArtefactKind::kSpike;
  std::vector<int> markers;  // model marker indices; a swap's two, a pair's two, else one
  int group = -1;            // the group of markers[0]
  int first_frame = 0, last_frame = 0;  // 0-based, inclusive
  double max_deviation_mm = 0.0, median_deviation_mm = 0.0, max_z = 0.0;
  int mates = 0;             // mates of markers[0] the evidence used
  std::string evidence;      // one line
};

struct ArtefactCheckResult {
  std::vector<ArtefactFinding> findings;  // by first frame, then marker
  std::vector<int> unchecked;             // markers without a mate to judge them by (unassigned ones too)
  int checked_markers = 0;
  int off_frames = 0;                     // marker-frames off their group, summed
};

// `points` in the model's marker order (model.markers).
ArtefactCheckResult CheckArtefacts(const ArtefactCheckOptions& options, const Trajectories& points, const FbmModel& model);

// The result as JSON (schema in README.md); frames are reported as the file counts them
// (first_frame_number + index) beside the 0-based index.
nlohmann::json ArtefactCheckToJson(const ArtefactCheckResult& result, const FbmModel& model,
                                   const ArtefactCheckOptions& options, int first_frame_number, double rate_hz);

}  // namespace fbm
