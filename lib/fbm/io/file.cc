#include "fbm/io/file.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "fbm/core/error.h"

namespace fbm {

namespace {

// Opens `path` for reading as a regular file: a directory, a FIFO (whose open would wait for a
// writer), a socket or a device is refused by name. Returns the descriptor and its size.
int OpenRegularFile(const std::string& path, std::size_t* size) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw Error(path + ": is a directory, not a file");
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw Error(path + ": cannot open: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int e = errno;
    ::close(fd);
    throw Error(path + ": cannot open: " + std::strerror(e));
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    throw Error(path + (S_ISDIR(st.st_mode) ? ": is a directory, not a file"
                                            : ": not a regular file (a FIFO, socket or device): fbm reads files"));
  }
  *size = static_cast<std::size_t>(st.st_size);
  return fd;
}

}  // namespace

std::vector<std::uint8_t> ReadFileBytes(const std::string& path) {
  std::size_t size = 0;
  const int fd = OpenRegularFile(path, &size);
  std::vector<std::uint8_t> bytes(size);
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::read(fd, bytes.data() + done, size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int e = errno;
      ::close(fd);
      throw Error(path + ": read error" + (n < 0 ? std::string(": ") + std::strerror(e) : ": the file shrank while read"));
    }
    done += static_cast<std::size_t>(n);
  }
  ::close(fd);
  return bytes;
}

MappedFile::MappedFile(const std::string& path) {
  const int fd = OpenRegularFile(path, &size_);
  if (size_ > 0) {
    // Small files are read at once; large ones page in as they are read (and Release drops
    // what is behind the reader).
    const int populate = size_ < (std::size_t{256} << 20) ? MAP_POPULATE : 0;
    void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE | populate, fd, 0);
    if (p == MAP_FAILED) {
      const int e = errno;
      ::close(fd);
      throw Error(path + ": cannot read: " + std::strerror(e));
    }
    data_ = static_cast<const std::uint8_t*>(p);
  }
  ::close(fd);
}

void MappedFile::Release(std::size_t offset, std::size_t length) const {
  if (data_ == nullptr || offset >= size_) return;
  const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  const std::size_t begin = (offset + page - 1) / page * page;
  const std::size_t end = std::min(size_, offset + length) / page * page;
  if (end > begin) ::madvise(const_cast<std::uint8_t*>(data_) + begin, end - begin, MADV_DONTNEED);
}

MappedFile::~MappedFile() {
  if (data_ != nullptr) ::munmap(const_cast<std::uint8_t*>(data_), size_);
}

AtomicFileWriter::AtomicFileWriter(const std::string& path)
    : path_(path), tmp_(path + ".tmp-" + std::to_string(::getpid())) {
  file_ = std::fopen(tmp_.c_str(), "wb");
  if (file_ == nullptr) throw Error(path_ + ": cannot write: " + std::strerror(errno));
}

AtomicFileWriter::~AtomicFileWriter() {
  if (committed_) return;
  if (file_ != nullptr) std::fclose(file_);
  std::remove(tmp_.c_str());
}

void AtomicFileWriter::Write(std::string_view bytes) {
  FBM_CHECK(file_ != nullptr && !committed_);
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    throw Error(path_ + ": cannot write: " + std::strerror(errno));
  }
}

void AtomicFileWriter::Commit() {
  FBM_CHECK(file_ != nullptr && !committed_);
  std::FILE* f = file_;
  file_ = nullptr;
  if (std::fclose(f) != 0) throw Error(path_ + ": cannot write: " + std::strerror(errno));  // the destructor removes tmp_
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) throw Error(path_ + ": cannot write: " + std::strerror(errno));
  committed_ = true;
}

void WriteFileAtomically(const std::string& path, std::string_view contents) {
  AtomicFileWriter out(path);
  out.Write(contents);
  out.Commit();
}

void CheckOutputPath(const std::string& path, const std::vector<std::string>& inputs) {
  if (path.empty()) return;
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path p(path);
  if (fs::is_directory(p, ec)) throw Error(path + ": cannot write: is a folder");
  for (const auto& in : inputs) {
    if (!in.empty() && fs::exists(p, ec) && fs::equivalent(p, fs::path(in), ec)) {
      throw Error(path + ": cannot write: it is the input file (fbm does not overwrite what it reads)");
    }
  }
  const fs::path folder = p.has_parent_path() ? p.parent_path() : fs::path(".");
  if (!fs::is_directory(folder, ec)) throw Error(path + ": cannot write: the folder " + folder.string() + " does not exist");
  if (::access(folder.c_str(), W_OK) != 0) throw Error(path + ": cannot write: " + std::strerror(errno));
}

std::string FileExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  if (!ext.empty() && ext[0] == '.') ext.erase(0, 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace fbm
