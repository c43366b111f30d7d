#pragma once
// The page of `fbm view`: one self-contained HTML file that shows a capture with its FBM in 3-D
// (experiments/fbm/view/viewer.js draws it with three.js). The data go into the page as a JSON
// block (markers, groups, tree, truth, joints) and base64 float32 arrays (positions, joint
// centres; NaN where a marker is not seen), with three.js itself: nothing is loaded when the
// page opens.

#include <string>

#include <nlohmann/json.hpp>

#include "fbm/core/capture.h"
#include "fbm/core/fbm_model.h"
#include "fbm/core/reference_structure.h"

namespace fbm::cli {

struct ViewInput {
  const Capture* capture = nullptr;
  std::string capture_name;
  const FbmModel* model = nullptr;
  std::string model_name;
  const nlohmann::json* joints = nullptr;          // joints.json of `fbm joints -o`, or null
  std::string joints_name;                         // its file, for messages
  const ReferenceStructure* truth = nullptr;       // or null
  // Every step-th frame goes into the page; 0 chooses the smallest step that keeps the page's
  // positions under kMaxViewSamples marker-frames.
  int step = 0;
};

// About 3 million marker-frames (36 MB of float32, 48 MB as base64) at most in a page.
inline constexpr long kMaxViewSamples = 3'000'000;

struct ViewPage {
  std::string html;
  int step = 1;        // the step used
  int frames = 0;      // frames in the page
  int joints = 0;        // joints of joints.json
  int joint_tracks = 0;  // joint centres drawn (those with a centre in some frame)
  int flagged = 0;     // markers whose group disagrees with the truth (with a truth)
};

// fbm::Error for inputs that do not fit together (a model marker missing from the capture, a
// joints.json of another model, ...), naming the file.
ViewPage BuildViewPage(const ViewInput& input);

// The markers whose group disagrees with the truth: those in a group whose majority segment is
// not theirs, and those outside the group that holds most of their segment. Markers of no group
// or no segment are not flagged. Indices into model.markers; truth_segment per model marker.
std::vector<int> MarkersDisagreeingWithTruth(const FbmModel& model, const std::vector<int>& truth_segment);

}  // namespace fbm::cli
