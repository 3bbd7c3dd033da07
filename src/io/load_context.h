// What every reader gets besides its bytes: the options, where notes go, how to find files
// next to the input (detached data), and the allocation ceiling.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "io/mapped_file.h"
#include "io/progress.h"
#include "volcast/io.h"

namespace volcast::io {

struct LoadContext {
  explicit LoadContext(const LoadOptions& o, std::string file = "");

  const LoadOptions& options;
  std::string path;                // the file or folder being read (for messages)
  std::filesystem::path baseDir;   // detached files are resolved against it
  bool allowExternalFiles = true;  // false when reading from memory (fuzzing)
  uint64_t maxBytes;               // ceiling for the voxels

  void note(const std::string& text) const;
  Progress progress(uint64_t total) const;
  // A detached file named in a header, relative to baseDir unless absolute. Throws when
  // external files are not allowed.
  std::string resolve(const std::string& name, const std::string& field) const;
  // Reads a file through the input guard, at most maxBytes (a folder, FIFO, device or a file
  // larger than the ceiling is BadInput naming path and field).
  std::shared_ptr<MappedFile> open(const std::string& file, const std::string& field) const;
  // resolve + open, for a detached data file named in a header field; errors name the header.
  std::shared_ptr<MappedFile> openDetached(const std::string& name, const std::string& field) const;
};

// A context that prints nothing (no progress bar; notes kept in `notes`): for the in-place
// mappers (nrrdInPlace, niftiInPlace), which every rank of a distributed job runs on one file.
struct SilentContext {
  explicit SilentContext(const std::string& file);
  SilentContext(const SilentContext&) = delete;
  SilentContext& operator=(const SilentContext&) = delete;
  std::vector<std::string> notes;
  LoadOptions options;
  LoadContext ctx;
};

// The bytes of all the parts' files (anything with a MappedFile `file`): one progress bar
// spans a header's detached data files.
template <class Parts>
uint64_t filesSize(const Parts& parts) {
  uint64_t total = 0;
  for (const auto& p : parts)
    total += p.file->size();
  return total;
}

}  // namespace volcast::io
