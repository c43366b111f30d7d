#pragma once
// Reading and writing a capture in whichever format a path names.
//  read:  .c3d, .trc, .tsv (a file with another extension is recognised by its content);
//  write: .c3d (Intel float unless told otherwise), .trc, .csv.

#include <cstdint>
#include <optional>
#include <span>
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
// The same from bytes in memory: `format` as the name's extension says (nullopt or kCsv: by
// content); `name` is used in messages.
Capture ParseCapture(std::span<const std::uint8_t> bytes, const std::string& name, std::optional<FileFormat> format,
                     const ReadOptions& options = {});

struct WriteOptions {
  C3dWriteOptions c3d;
};

// Writes atomically in the format of the extension; fbm::Error for an unsupported one.
void WriteCapture(const Capture& capture, const std::string& path, const WriteOptions& options = {});

}  // namespace fbm
