#pragma once
// Reading and writing a capture in whichever format a path names.
//  read:  .c3d, .trc, .tsv (a file with another extension is recognised by its content);
//  write: .c3d (Intel float unless told otherwise), .trc, .csv.

#include <optional>
#include <string>

#include "fbm/core/capture.h"
#include "fbm/io/c3d_writer.h"
#include "fbm/io/read_options.h"

namespace fbm {

enum class FileFormat { kC3d, kTrc, kTsv, kCsv };

// By extension (case-insensitive), or nullopt.
std::optional<FileFormat> FormatFromExtension(const std::string& path);

// Reads any supported file. Throws fbm::Error naming the file when it cannot be read, is of an
// unknown format, or holds no markers or no frames.
Capture ReadCapture(const std::string& path, const ReadOptions& options = {});

struct WriteOptions {
  C3dWriteOptions c3d;
};

// Writes atomically in the format of the extension; fbm::Error for an unsupported one.
void WriteCapture(const Capture& capture, const std::string& path, const WriteOptions& options = {});

}  // namespace fbm
