// A whole input file as bytes: memory-mapped copy-on-write (so a volume can wrap its voxels in
// place without a second copy), or an owned buffer for what cannot be mapped (pipes, empty
// files) and for in-memory input (fuzzing, zip members).
#pragma once

#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace volcast::io {

class MappedFile {
 public:
  // Throws BadInput naming the file when it cannot be opened or read.
  static std::shared_ptr<MappedFile> open(const std::string& path);
  // Takes a copy of in-memory bytes (never wrapped by a volume).
  static std::shared_ptr<MappedFile> fromBytes(std::span<const std::byte> bytes, std::string name);
  ~MappedFile();
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  std::span<const std::byte> bytes() const noexcept { return {data_, size_}; }
  std::size_t size() const noexcept { return size_; }
  const std::string& name() const noexcept { return name_; }
  // Writable (private, copy-on-write) view for Volume::wrap; null unless memory-mapped.
  std::byte* mutableMappedData() const noexcept { return mapped_ ? data_ : nullptr; }
  // Tells the kernel the pages will be read once, front to back.
  void adviseSequential() const noexcept;

 private:
  MappedFile() = default;
  std::string name_;
  std::byte* data_ = nullptr;
  std::size_t size_ = 0;
  bool mapped_ = false;
  std::vector<std::byte> owned_;
};

}  // namespace volcast::io
