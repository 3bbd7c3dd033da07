#include "io/mapped_file.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "volcast/error.h"

namespace volcast::io {

namespace {
struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};
}  // namespace

std::shared_ptr<MappedFile> MappedFile::open(const std::string& path) {
  std::shared_ptr<MappedFile> f(new MappedFile);
  f->name_ = path;
  Fd fd{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  if (fd.fd < 0) throwBadInput(path, "file", "a readable file", std::strerror(errno));
  struct stat st {};
  if (::fstat(fd.fd, &st) != 0)
    throwBadInput(path, "file", "a readable file", std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throwBadInput(path, "file", "a file", "a directory");
  if (S_ISREG(st.st_mode) && st.st_size > 0) {
    // Private + writable: pages stay shared with the page cache until someone writes.
    // MAP_NORESERVE: mapping a file larger than memory commits nothing (readers refuse such
    // volumes by size before touching them).
    const std::size_t size = std::size_t(st.st_size);
    void* p = ::mmap(nullptr, size, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_NORESERVE, fd.fd, 0);
    if (p == MAP_FAILED) {
      throw Error(ErrorKind::Runtime, path + ": cannot memory-map " + std::to_string(size) +
                                          " bytes: " + std::strerror(errno));
    }
    f->data_ = static_cast<std::byte*>(p);
    f->size_ = size;
    f->mapped_ = true;
    return f;
  }
  // Not mappable (a pipe, an empty or special file): read it.
  std::byte buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd.fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      throwBadInput(path, "file", "a readable file", std::strerror(errno));
    }
    if (n == 0) break;
    f->owned_.insert(f->owned_.end(), buf, buf + n);
  }
  f->data_ = f->owned_.data();
  f->size_ = f->owned_.size();
  return f;
}

std::shared_ptr<MappedFile> MappedFile::fromBytes(std::span<const std::byte> bytes,
                                                  std::string name) {
  std::shared_ptr<MappedFile> f(new MappedFile);
  f->name_ = std::move(name);
  f->owned_.assign(bytes.begin(), bytes.end());
  f->data_ = f->owned_.data();
  f->size_ = f->owned_.size();
  return f;
}

MappedFile::~MappedFile() {
  if (mapped_) ::munmap(data_, size_);
}

void MappedFile::adviseSequential() const noexcept {
  if (mapped_) ::madvise(data_, size_, MADV_SEQUENTIAL);
}

}  // namespace volcast::io
