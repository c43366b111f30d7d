#pragma once
// TRC (Motion Analysis / OpenSim marker files).
//
// Reading is tolerant of what real files do: CRLF line ends, trailing tabs, header values
// separated by runs of blanks (or double tabs), a blank line before the data, and gaps written as
// blank cells (or NaN). A sample with any blank coordinate is missing. The Units field (mm, cm, m)
// is honoured: coordinates are converted to mm. NumFrames and NumMarkers are checked against
// what the file holds, with a warning when they disagree (the file's content wins).
//
// Writing produces OpenSim's layout (tab-separated, header rows, a blank line), coordinates in
// mm with 6 decimals, and a gap as three blank cells: never NaN, which OpenSim cannot read.

#include <string>
#include <string_view>

#include "fbm/core/capture.h"
#include "fbm/io/read_options.h"

namespace fbm {

Capture ReadTrc(const std::string& path, const ReadOptions& options = {});
Capture ParseTrc(std::string_view text, const std::string& name, const ReadOptions& options = {});

std::string EncodeTrc(const Capture& capture, const std::string& file_name);
void WriteTrc(const Capture& capture, const std::string& path);

}  // namespace fbm
