#pragma once
// Shared helpers for the test suites: real recordings (through FBM_DATA_DIR), generated captures
// from a fixed seed, and temporary paths.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fbm/core/capture.h"
#include "fbm/core/data_dir.h"
#include "fbm/core/fbm_model.h"

namespace fbm::testing {

// DataDir()/relative.
std::string RealFile(const std::string& relative);

// Skips the current test, naming the missing file, when a real recording is absent.
#define FBM_REQUIRE_REAL_FILE(path)                                                        \
  do {                                                                                     \
    if (!std::filesystem::exists(path)) {                                                  \
      GTEST_SKIP() << "real recording not found: " << (path)                               \
                   << " (set FBM_DATA_DIR to the folder of ../shared/data/real)";          \
    }                                                                                      \
  } while (false)

struct RandomCaptureOptions {
  int num_markers = 10;
  int num_frames = 200;
  double gap_fraction = 0.1;  // fraction of samples missing, in runs
  bool with_quality = true;   // residuals (steps of 0.1 mm) and camera masks
  std::uint64_t seed = 1;
};

// Smooth random walks, coordinates multiples of 1/256 mm and so representable as float (so float C3D round trips are exact),
// gaps in runs of 1-20 frames, labels M000, M001, ...
Capture MakeRandomCapture(const RandomCaptureOptions& options);

// Coordinates of every magnitude (1e-6 mm to 1e5 mm, both signs), 10 % gaps: not multiples of
// anything, so a text round trip keeps them only if it writes every float exactly.
Capture MakeAnyFloatCapture();

// The indices i with values[i] == value (the markers of one segment of a generated body).
std::vector<int> IndicesOf(const std::vector<int>& values, int value);

// The model an inference would give if it were right: one group per segment (markers in index
// order, the first initial), parents as segment_parent, rooted at segment 0.
FbmModel ModelOfSegments(const std::vector<std::string>& labels, const std::vector<int>& marker_segment,
                         const std::vector<int>& segment_parent);

// A fresh path under the test temporary directory.
std::string TempPath(const std::string& name);

}  // namespace fbm::testing
