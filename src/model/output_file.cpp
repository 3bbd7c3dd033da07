// Writing outputs (include/volcast/output_file.h): checked against the inputs, atomic.
#include "volcast/output_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "model/signal_cleanup.h"
#include "volcast/error.h"
#include "volcast/input_file.h"

namespace volcast {

namespace {

namespace fs = std::filesystem;

// The file a write to path lands in: a symlink's target, a relative path made absolute.
fs::path writeTarget(const std::string& path) {
  std::error_code ec;
  const fs::path abs = fs::absolute(fs::path(path), ec);
  fs::path p = fs::weakly_canonical(abs, ec);
  return ec ? abs : p;
}

bool samePath(const fs::path& a, const std::string& b) {
  std::error_code ec;
  const fs::path cb = fs::weakly_canonical(fs::absolute(fs::path(b), ec), ec);
  return !ec && a == cb;
}

[[noreturn]] void cannotWrite(const std::string& flag, const std::string& path,
                              const std::string& why) {
  throw Error(ErrorKind::Runtime, flag + ": cannot write " + path + ": " + why);
}

}  // namespace

void refuseOverwritingInput(const std::string& path, const std::string& flag) {
  struct stat st {};
  const bool exists = ::stat(path.c_str(), &st) == 0;
  const fs::path target = writeTarget(path);
  for (const FileIdentity& in : inputsRead()) {
    const bool sameFile = exists && in.device == uint64_t(st.st_dev) && in.inode == st.st_ino;
    if (sameFile || samePath(target, in.path)) {
      throwBadInput(path, flag, "an output that is not one of the inputs",
                    "the input " + in.path + " (the same file: writing would destroy it)");
    }
  }
}

void checkOutputPath(const std::string& path, const std::string& flag) {
  if (path.empty()) throw Error(ErrorKind::Usage, flag + ": expected a file path, found ''");
  const fs::path target = writeTarget(path);
  struct stat st {};
  if (::stat(target.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) cannotWrite(flag, path, "it is a folder");
    if (!S_ISREG(st.st_mode)) cannotWrite(flag, path, "it is not a regular file");
    if (::access(target.c_str(), W_OK) != 0) cannotWrite(flag, path, "it is read-only");
  }
  const fs::path dir = target.parent_path();
  struct stat ds {};
  if (::stat(dir.c_str(), &ds) != 0 || !S_ISDIR(ds.st_mode)) {
    cannotWrite(flag, path, "no folder " + dir.string());
  }
  if (::access(dir.c_str(), W_OK | X_OK) != 0) {
    cannotWrite(flag, path, "folder " + dir.string() + " is not writable");
  }
  refuseOverwritingInput(path, flag);
}

std::string outputExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

AtomicOutput::AtomicOutput(const std::string& path, const std::string& flag)
    : path_(path), flag_(flag) {
  checkOutputPath(path, flag);
  const fs::path target = writeTarget(path);
  target_ = target.string();
  static std::atomic<unsigned> counter{0};
  struct stat old {};
  const bool replacing = ::stat(target_.c_str(), &old) == 0;
  int fd = -1;
  for (int attempt = 0; fd < 0 && attempt < 100; ++attempt) {
    std::string name = ".";  // appended, not "." + ...: GCC 12's -Wrestrict false positive
    name += target.filename().string() + ".volcast-tmp-" + std::to_string(::getpid()) + "-" +
            std::to_string(counter++);
    temp_ = (target.parent_path() / name).string();
    // Registered before it exists: a signal between creating and registering the file would
    // leave it behind (unlinking a name not yet created is harmless).
    slot_ = detail::registerTempFile(temp_.c_str());
    fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) break;
    const int err = errno;
    detail::unregisterTempFile(slot_);
    slot_ = -1;
    errno = err;
    if (err != EEXIST) break;
  }
  if (fd < 0) cannotWrite(flag, path, std::strerror(errno));
  if (replacing) ::fchmod(fd, old.st_mode & 07777);  // keep the replaced file's permissions
  file_ = ::fdopen(fd, "wb");
  if (!file_) {
    ::close(fd);
    fail(std::strerror(errno));
  }
}

AtomicOutput::~AtomicOutput() {
  if (file_) std::fclose(file_);
  if (!committed_) ::unlink(temp_.c_str());
  detail::unregisterTempFile(slot_);
}

void AtomicOutput::fail(const std::string& what) {
  throw Error(ErrorKind::Runtime, path_ + ": write failed: " + what);
}

void AtomicOutput::write(const void* data, std::size_t n) {
  if (n > 0 && std::fwrite(data, 1, n, file_) != n) {
    fail(std::strerror(errno));
  }
}

void AtomicOutput::commit() {
  const bool flushed = std::fflush(file_) == 0 && ::fsync(::fileno(file_)) == 0;
  const int err = errno;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!flushed || !closed) fail(std::strerror(flushed ? errno : err));
  refuseOverwritingInput(path_, flag_);  // again: an input may have been read since
  if (::rename(temp_.c_str(), target_.c_str()) != 0) fail(std::strerror(errno));
  committed_ = true;
}

void writeFileAtomically(const std::string& path, std::string_view bytes, const std::string& flag) {
  AtomicOutput out(path, flag);
  out.write(bytes.data(), bytes.size());
  out.commit();
}

}  // namespace volcast
