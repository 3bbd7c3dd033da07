// The one way volcast opens a file it reads (volumes, detached data files, sidecars, TF files):
// regular files only, never blocking, never reading more than the file holds, and recorded so
// that no output can later overwrite it (output_file.h).
//
// A FIFO, a device (/dev/zero, /dev/urandom), a socket, a folder or a symlink loop is refused
// with BadInput (exit 2) naming the path and what it is: volumes and TF files are read by size,
// and a stream has none (a pipe would also block, a device never end).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace volcast {

// What a file is, by identity: the same device and inode is the same file whatever the path.
struct FileIdentity {
  uint64_t device = 0, inode = 0;
  std::string path;  // as it was opened (for messages)
};

// An open regular file (O_RDONLY, close-on-exec), recorded as an input of this process.
class InputFile {
 public:
  // Throws BadInput "path: field: expected a regular file, found a FIFO" and the like.
  explicit InputFile(const std::string& path, const std::string& field = "file");
  ~InputFile();
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  int fd() const noexcept { return fd_; }
  uint64_t size() const noexcept { return size_; }  // at open time
  const std::string& path() const noexcept { return path_; }
  // Reads exactly n bytes at offset into dst; a file that shrank since it was opened throws
  // BadInput naming it ("expected N bytes, found M: the file shrank while being read").
  void readExactly(void* dst, uint64_t n, uint64_t offset = 0) const;

 private:
  int fd_ = -1;
  uint64_t size_ = 0;
  std::string path_, field_;
};

// A whole small file (a TF, a sidecar, a header) of at most maxBytes: larger is BadInput.
std::string readInputFile(const std::string& path, uint64_t maxBytes,
                          const std::string& field = "file");

// The identity of an existing regular file, checked like InputFile and recorded as an input
// (for files a library opens by name: GDCM, libtiff, OpenVDB).
FileIdentity requireInputFile(const std::string& path, const std::string& field = "file");

// Checks that path exists (a folder is fine) and is no symlink loop: BadInput otherwise.
void requireExistingPath(const std::string& path, const std::string& field = "file");

// Every file opened through this module so far (one entry per identity).
std::vector<FileIdentity> inputsRead();

}  // namespace volcast
