#include "io/load_context.h"

#include <cstdio>

#include "volcast/error.h"

namespace volcast::io {

LoadContext::LoadContext(const LoadOptions& o, std::string file)
    : options(o),
      path(std::move(file)),
      baseDir(std::filesystem::path(path).parent_path()),
      maxBytes(o.maxBytes.value_or(physicalMemoryBytes())) {}

SilentContext::SilentContext(const std::string& file)
    : options([this] {
        LoadOptions o;
        o.progress = false;
        o.notes = &notes;
        return o;
      }()),
      ctx(options, file) {}

void LoadContext::note(const std::string& text) const {
  const std::string line = path.empty() ? text : path + ": " + text;
  if (options.notes) {
    options.notes->push_back(line);
  } else {
    std::fprintf(stderr, "volcast: note: %s\n", line.c_str());
  }
}

Progress LoadContext::progress(uint64_t total) const {
  return ProgressBar::onStderr("loading " + std::filesystem::path(path).filename().string(), total,
                               options.progress);
}

std::string LoadContext::resolve(const std::string& name, const std::string& field) const {
  if (!allowExternalFiles) {
    throwBadInput(path, field, "data in the same file (reading from memory)",
                  "a detached file '" + name + "'");
  }
  if (name.empty()) throwBadInput(path, field, "a file name", "an empty name");
  const std::filesystem::path p(name);
  return (p.is_absolute() ? p : baseDir / p).string();
}

std::shared_ptr<MappedFile> LoadContext::open(const std::string& file,
                                              const std::string& field) const {
  return MappedFile::open(file, maxBytes, field);
}

std::shared_ptr<MappedFile> LoadContext::openDetached(const std::string& name,
                                                      const std::string& field) const {
  const std::string p = resolve(name, field);
  try {
    return open(p, "file");
  } catch (const Error& e) {
    throwBadInput(path, field, "a readable detached data file", e.what());
  }
}

}  // namespace volcast::io
