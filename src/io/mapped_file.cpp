#include "io/mapped_file.h"

#include <algorithm>
#include <cstring>

#include "volcast/error.h"
#include "volcast/input_file.h"

namespace volcast::io {

std::shared_ptr<MappedFile> MappedFile::read(const std::string& path, uint64_t limit,
                                             const std::string& field, bool prefix) {
  const InputFile in(path, field);
  if (!prefix && in.size() > limit) {
    throwBadInput(path, "file size",
                  "at most " + std::to_string(limit) +
                      " bytes (the memory ceiling; --mmap maps raw and NRRD volumes larger "
                      "than memory)",
                  std::to_string(in.size()) + " bytes");
  }
  std::shared_ptr<MappedFile> f(new MappedFile);
  f->name_ = path;
  f->size_ = std::size_t(std::min(in.size(), limit));
  // Uninitialised (not zero-filled): every byte is read over at once.
  f->data_.reset(new std::byte[std::max<std::size_t>(f->size_, 1)]);
  in.readExactly(f->data_.get(), f->size_);
  f->wrappable_ = !prefix;
  return f;
}

std::shared_ptr<MappedFile> MappedFile::open(const std::string& path, uint64_t maxBytes,
                                             const std::string& field) {
  return read(path, maxBytes, field, false);
}

std::shared_ptr<MappedFile> MappedFile::openPrefix(const std::string& path, std::size_t n) {
  return read(path, n, "file", true);
}

std::shared_ptr<MappedFile> MappedFile::fromBytes(std::span<const std::byte> bytes,
                                                  std::string name) {
  std::shared_ptr<MappedFile> f(new MappedFile);
  f->name_ = std::move(name);
  f->size_ = bytes.size();
  f->data_.reset(new std::byte[std::max<std::size_t>(f->size_, 1)]);
  if (!bytes.empty()) std::memcpy(f->data_.get(), bytes.data(), bytes.size());
  return f;
}

}  // namespace volcast::io
