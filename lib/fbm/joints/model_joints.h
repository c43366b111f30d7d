#pragma once
// Joint centres of an inferred FBM model, and the check of its parent links (issue 6, part 3).
//
// For every group: its segment poses (segment_poses.h). For every unordered pair of groups: a
// joint-centre fit (joint_centre.h; SCoRE when both have poses, a sphere fit when one has). The
// residual of a pair (rms_gap_mm) counts when the fit is usable or degenerate (a hinge: the
// least-squares minimum is attained along its axis but is well defined); pairs that hardly move
// relative to each other (kNoMotion) fit any point and pairs without poses have no fit, so
// neither competes. A group's candidates are all groups outside its own subtree of the voted
// tree. The voted link is flagged when a candidate has a smaller residual than the voted parent,
// or when the group does not move relative to its voted parent at all; a voted link without a
// fit (kNoPose, kTooFewFrames) is not checked, and says so in flag_reason.
//
// The residual compares like with like only within one method: SCoRE's is the RMS distance
// between the centre's two images, a sphere fit's the RMS radial residual.
//
// relink = true (a documented variant; the paper's voting is the default) chooses parents by
// joint residual instead: the minimum spanning tree of the pairs with a residual, weighted by it
// (Prim, from the voted root), rooted at the voted root. Voted links the fits cannot judge (no
// pose, too few frames, no relative motion) are kept (weight 0); a group that no fitted pair
// reaches keeps its voted parent.

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fbm/core/fbm_model.h"
#include "fbm/core/trajectories.h"
#include "fbm/joints/joint_centre.h"
#include "fbm/joints/segment_poses.h"

namespace fbm {

struct ModelJointsOptions {
  SegmentPosesOptions poses;
  JointCentreOptions joint;
  bool relink = false;
  int num_threads = 0;  // pair fits in parallel; 0 = hardware concurrency
  // Called after each pair fit (n (n - 1) / 2 for n groups), from the worker threads, so it must
  // be thread-safe; for progress bars. Null: none.
  std::function<void()> on_pair_fitted;

  bool IsValid(std::string* error) const;
  nlohmann::json ToJson() const;
};

struct JointCandidate {
  int group = 0;
  double rms_gap_mm = 0.0;
  JointStatus status = JointStatus::kOk;
};

struct GroupLink {
  int group = 0;
  int voted_parent = -1;  // from the model
  int parent = -1;        // the one used: voted, or relinked
  JointCentre joint;      // to `parent` (parent in the parent role); empty for the root
  std::vector<JointCandidate> candidates;  // groups outside this group's voted subtree, by residual
  int best_candidate = -1;                 // smallest residual, -1 if no candidate has one
  bool flagged = false;                    // the voted link is not the best candidate
  std::string flag_reason;                 // why flagged, or why not checked; "" otherwise
};

struct ModelJoints {
  std::vector<SegmentPoses> poses;  // per group (model.groups order)
  std::vector<GroupLink> links;     // per group
  int root_group = 0;
  bool relinked = false;
  std::vector<int> flagged_groups;

  std::vector<int> Parents() const;  // per group, the parent used (-1 for the root)
};

// trajectories: the capture the model was inferred from (same markers in the same order).
ModelJoints FitModelJoints(const ModelJointsOptions& options, const Trajectories& trajectories, const FbmModel& model);

// joints.json (schema in README.md). Marker labels come from the model.
nlohmann::json ModelJointsToJson(const ModelJoints& joints, const FbmModel& model, const ModelJointsOptions& options);

}  // namespace fbm
