// Opening inputs (include/volcast/input_file.h): regular files only, recorded by identity.
#include "volcast/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <mutex>

#include "volcast/error.h"

namespace volcast {

namespace {

std::mutex& registryMutex() {
  static std::mutex m;
  return m;
}

std::vector<FileIdentity>& registry() {
  static std::vector<FileIdentity> r;
  return r;
}

void record(const struct stat& st, const std::string& path) {
  const std::lock_guard lock(registryMutex());
  auto& r = registry();
  const bool known = std::any_of(r.begin(), r.end(), [&](const FileIdentity& f) {
    return f.device == uint64_t(st.st_dev) && f.inode == uint64_t(st.st_ino);
  });
  if (!known) r.push_back({uint64_t(st.st_dev), uint64_t(st.st_ino), path});
}

// What a non-regular file is, for "expected a regular file, found ...".
std::string kindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe: a stream has no size to read by)";
  if (S_ISCHR(mode)) return "a character device (a stream has no size to read by)";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

[[noreturn]] void throwOpenError(const std::string& path, const std::string& field, int err) {
  if (err == ELOOP) {
    throwBadInput(path, field, "a regular file", "a symlink loop (too many levels of links)");
  }
  if (err == ENOENT) throwBadInput(path, field, "an existing file", "no such file or directory");
  throwBadInput(path, field, "a readable regular file", std::strerror(err));
}

}  // namespace

InputFile::InputFile(const std::string& path, const std::string& field)
    : path_(path), field_(field) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer (it is refused below).
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
  if (fd_ < 0) throwOpenError(path, field, errno);
  struct stat st {};
  if (::fstat(fd_, &st) != 0) {
    const int err = errno;
    ::close(fd_);
    throwOpenError(path, field, err);
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd_);
    throwBadInput(path, field, "a regular file", kindOf(st.st_mode));
  }
  ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) & ~O_NONBLOCK);
  size_ = uint64_t(st.st_size);
  record(st, path);
}

InputFile::~InputFile() {
  if (fd_ >= 0) ::close(fd_);
}

void InputFile::readExactly(void* dst, uint64_t n, uint64_t offset) const {
  auto* out = static_cast<char*>(dst);
  uint64_t done = 0;
  while (done < n) {
    const std::size_t want = std::size_t(std::min<uint64_t>(n - done, uint64_t(1) << 30));
    const ssize_t got = ::pread(fd_, out + done, want, off_t(offset + done));
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) throwBadInput(path_, field_, "a readable file", std::strerror(errno));
    if (got == 0) {
      throwBadInput(path_, "file size",
                    std::to_string(offset + n) + " bytes (its size when opened)",
                    std::to_string(offset + done) + ": the file shrank while being read");
    }
    done += uint64_t(got);
  }
}

std::string readInputFile(const std::string& path, uint64_t maxBytes, const std::string& field) {
  const InputFile f(path, field);
  if (f.size() > maxBytes) {
    throwBadInput(path, "file size", "at most " + std::to_string(maxBytes) + " bytes",
                  std::to_string(f.size()) + " bytes");
  }
  std::string text(std::size_t(f.size()), '\0');
  f.readExactly(text.data(), text.size());
  return text;
}

FileIdentity requireInputFile(const std::string& path, const std::string& field) {
  const InputFile f(path, field);
  struct stat st {};
  ::fstat(f.fd(), &st);
  return {uint64_t(st.st_dev), uint64_t(st.st_ino), path};
}

void requireExistingPath(const std::string& path, const std::string& field) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throwOpenError(path, field, errno);
}

std::vector<FileIdentity> inputsRead() {
  const std::lock_guard lock(registryMutex());
  return registry();
}

}  // namespace volcast
