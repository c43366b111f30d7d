#pragma once
// Qualisys Track Manager TSV 3-D export (the layout the MoCap Toolbox reads and writes):
// KEY<TAB>value header lines (NO_OF_FRAMES, NO_OF_MARKERS, FREQUENCY, MARKER_NAMES, ...), then
// one row per frame of X Y Z per marker, optionally preceded by Frame and Time columns (newer QTM
// exports, which also write a "Frame Time ..." column-name row). Coordinates are mm. A blank or
// NaN cell is a gap; with ReadOptions::zero_is_missing a sample at exactly (0,0,0) is a gap too
// (old QTM exports wrote gaps that way).

#include <string>
#include <string_view>

#include "fbm/core/capture.h"
#include "fbm/io/read_options.h"

namespace fbm {

Capture ReadTsv(const std::string& path, const ReadOptions& options = {});
Capture ParseTsv(std::string_view text, const std::string& name, const ReadOptions& options = {});

// The QTM 3-D export layout with Frame and Time columns; gaps as empty cells; coordinates in the
// shortest form that reads back to the same float. A label with a tab or a line break cannot be
// written (fbm::Error). A sample at exactly (0,0,0) reads back as a gap unless
// ReadOptions::zero_is_missing is off (the old QTM convention).
std::string EncodeTsv(const Capture& capture);
void WriteTsv(const Capture& capture, const std::string& path);

}  // namespace fbm
