#pragma once
// Whole-file input and all-or-nothing output. Every fbm writer goes through
// WriteFileAtomically or AtomicFileWriter, so a failed or interrupted run never leaves a
// half-written file.

#include <cstdint>
#include <cstdio>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace fbm {

// The bytes of a file. Throws fbm::Error("PATH: cannot open: <reason>") when it cannot be read.
std::vector<std::uint8_t> ReadFileBytes(const std::string& path);

// A file mapped read-only into memory (no copy: a cached file costs no page zeroing), for the
// readers. Throws fbm::Error("PATH: cannot open: <reason>").
class MappedFile {
 public:
  explicit MappedFile(const std::string& path);
  ~MappedFile();
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  std::span<const std::uint8_t> bytes() const { return {data_, size_}; }
  std::string_view text() const { return {reinterpret_cast<const char*>(data_), size_}; }
  // Tells the kernel the whole pages within [offset, offset + length) are no longer needed:
  // they leave this process's memory (a later read would fetch them again). Readers of large
  // files call it behind their cursor so that the file and what it decodes to are not both held.
  void Release(std::size_t offset, std::size_t length) const;

 private:
  const std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
};

// All-or-nothing output written piece by piece, for outputs too large to build in memory first:
// the pieces go to "PATH.tmp-<pid>" next to `path`, which Commit() renames onto `path`. A writer
// destroyed before Commit() (an error, an exception anywhere in between) removes the temporary
// file, so `path` is never half-written and an earlier file there is kept. Failures throw
// fbm::Error naming the path and the reason.
class AtomicFileWriter {
 public:
  explicit AtomicFileWriter(const std::string& path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  void Write(std::string_view bytes);
  void Commit();

 private:
  std::string path_, tmp_;
  std::FILE* file_ = nullptr;
  bool committed_ = false;
};

// Writes `contents` to "PATH.tmp-<pid>" next to `path`, then renames it onto `path`. On failure
// the temporary file is removed and fbm::Error names the path and the reason.
void WriteFileAtomically(const std::string& path, std::string_view contents);

// Checks, before any work is done, that `path` can be written as an output: its folder exists and
// is writable, it is not a folder itself, and it is none of `inputs` (fbm never overwrites what it
// reads; `-o` given the capture's own path is a typo that would destroy the recording).
// fbm::Error naming the path otherwise. An empty path (no such output asked for) passes.
void CheckOutputPath(const std::string& path, const std::vector<std::string>& inputs);

// The lower-case extension without the dot ("c3d" for "a/b.C3D"), or "".
std::string FileExtension(const std::string& path);

}  // namespace fbm
