// A whole input file as bytes in memory, read through the input guard (volcast/input_file.h),
// or a copy of in-memory input (fuzzing, zip members). Read, not memory-mapped: a file that
// another process truncates while volcast reads or renders it then fails with a message naming
// it, where mapped pages would raise SIGBUS. A raw volume wraps these bytes in place (one copy
// in memory, as a mapping would have been once touched); `--mmap` (mapped_volume.h) is the
// path for volumes larger than memory.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

namespace volcast::io {

class MappedFile {
 public:
  // Reads a regular file of at most maxBytes bytes; throws BadInput naming the file (and field)
  // when it is not a regular file, cannot be read, is larger, or shrinks while being read.
  static std::shared_ptr<MappedFile> open(const std::string& path, uint64_t maxBytes,
                                          const std::string& field = "file");
  // The first bytes of a file (at most n), for detecting its format.
  static std::shared_ptr<MappedFile> openPrefix(const std::string& path, std::size_t n);
  // Takes a copy of in-memory bytes (never wrapped by a volume).
  static std::shared_ptr<MappedFile> fromBytes(std::span<const std::byte> bytes, std::string name);
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  std::span<const std::byte> bytes() const noexcept { return {data_.get(), size_}; }
  std::size_t size() const noexcept { return size_; }
  const std::string& name() const noexcept { return name_; }
  // The bytes a volume may wrap and modify in place (Volume::wrap, byte swaps); null for
  // in-memory input, which stays untouched.
  std::byte* wrappableData() const noexcept { return wrappable_ ? data_.get() : nullptr; }

 private:
  MappedFile() = default;
  static std::shared_ptr<MappedFile> read(const std::string& path, uint64_t limit,
                                          const std::string& field, bool prefix);
  std::string name_;
  std::unique_ptr<std::byte[]> data_;
  std::size_t size_ = 0;
  bool wrappable_ = false;
};

}  // namespace volcast::io
