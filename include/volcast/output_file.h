// The one way volcast writes a file (images, NRRD, timelines, TF files, benchmark reports):
//   - never over a file this process read (input_file.h): refused with BadInput (exit 2) naming
//     both paths, whatever the route (the same path, a symlink, a hard link, a detached file);
//   - never a partial file: the bytes go to a temporary file beside the target, renamed over it
//     only when complete; a failed write, an exception or SIGINT/SIGTERM/SIGHUP removes it.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

namespace volcast {

// BadInput when path resolves to an input: the same device and inode, or the same path once
// links are resolved.
void refuseOverwritingInput(const std::string& path, const std::string& flag);

// What can be checked before any work: the path is not empty (Usage), not a folder, its folder
// exists and is writable, an existing file there is writable (Runtime), and it is no input.
void checkOutputPath(const std::string& path, const std::string& flag);

// The lower-case extension with its dot (".png"), for choosing an output format.
std::string outputExtension(const std::string& path);

class AtomicOutput {
 public:
  // Checks path (checkOutputPath) and creates the temporary file ".NAME.volcast-tmp-PID-N" in
  // its folder (through a symlink: in the folder of the file it points to).
  explicit AtomicOutput(const std::string& path, const std::string& flag = "output");
  ~AtomicOutput();  // removes the temporary file unless committed
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;

  std::FILE* stream() const noexcept { return file_; }
  // For libraries that open files by name (OpenEXR): they write here, commit() renames it.
  const std::string& tempPath() const noexcept { return temp_; }
  const std::string& path() const noexcept { return path_; }
  // Throws Runtime "PATH: write failed: REASON" (a full disk, an I/O error).
  void write(const void* data, std::size_t n);
  // Flushes, syncs and closes the temporary file, then renames it over the target.
  void commit();

 private:
  void fail(const std::string& what);
  std::string path_, target_, temp_, flag_;
  std::FILE* file_ = nullptr;
  int slot_ = -1;  // in the signal-cleanup registry
  bool committed_ = false;
};

// The whole of bytes into path, atomically.
void writeFileAtomically(const std::string& path, std::string_view bytes,
                         const std::string& flag = "output");

}  // namespace volcast
