#pragma once
// C3D reader (c3d.org "The C3D File Format User Guide", 2008, and the c3d.org sample suite).
//
// Reads the 3-D point data of every processor type (Intel, DEC/VAX, SGI/MIPS) and both storage
// kinds (scaled int16 when POINT:SCALE > 0, float when < 0), into millimetres.
//  - The 4th word of each point is the residual word: negative means the sample is invalid;
//    otherwise bits 8-14 are the camera mask and the low byte times |POINT:SCALE| is the residual.
//    Float files store the same word as a float, which is converted to an integer first.
//  - Labels come from POINT:LABELS, LABELS2, LABELS3 ... and only the first POINT:USED are used.
//    Empty labels become "Point<N>"; duplicates are made unique ("RKNE" -> "RKNE_2") with a
//    warning.
//  - Frame counts above 65535: TRIAL:ACTUAL_START_FIELD/END_FIELD, POINT:LONG_FRAMES and a float
//    POINT:FRAMES are consulted; the largest count that the file size supports is used.
//  - The data start: header word 9 wins when the file size agrees with it; otherwise
//    POINT:DATA_START is tried (both read as unsigned), with a warning.
//  - POINT:UNITS mm, cm, m (or missing: mm, recorded as missing) is converted to mm.
//  - Analog samples between point frames are skipped (header word 3 gives their number).
//  - Parameters are found by following each entry's next-entry pointer, so a malformed
//    description (a missing length byte, as in OptiTrack files) does not derail the parse.
// Every parameter is kept in Capture::c3d_parameters for a later write.
//
// Errors (fbm::Error, one line naming the file): not a C3D file, an unknown processor type,
// a parameter pointer that leaves the file or points backwards, a parameter claiming more bytes
// than remain, and data shorter than the header declares (a truncated file). Counts are checked
// against the file size before anything is allocated.

#include <cstdint>
#include <span>
#include <string>

#include "fbm/core/capture.h"
#include "fbm/io/file.h"
#include "fbm/io/read_options.h"

namespace fbm {

Capture ReadC3d(const std::string& path, const ReadOptions& options = {});

// The same from bytes in memory; `name` is used in messages and SourceInfo::path.
// `source`, when the bytes are a mapped file: its pages are released behind the decoder.
Capture ParseC3d(std::span<const std::uint8_t> bytes, const std::string& name,
                 const ReadOptions& options = {}, const MappedFile* source = nullptr);

}  // namespace fbm
