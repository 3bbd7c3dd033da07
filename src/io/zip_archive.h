// Reading members of a .zip through libzip (libzip-dev; consistency checks on): enough for a
// zip'd DICOM series. Sizes are bounded before anything is expanded: a member's declared size
// against the caller's limit, and the bytes read never beyond it (a lying size is an error).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

struct zip;

namespace volcast::io {

struct ZipMember {
  std::string name;
  uint16_t method = 0;  // 0 stored, 8 deflate, ...
  uint64_t compressedSize = 0, size = 0;
  uint64_t index = 0;  // in the archive
  bool isDirectory() const { return !name.empty() && name.back() == '/'; }
};

class ZipArchive {
 public:
  // Opens the archive over bytes (which must outlive it); throws BadInput naming the archive
  // and field.
  ZipArchive(std::span<const std::byte> bytes, std::string name);
  ZipArchive(const ZipArchive&) = delete;
  ZipArchive& operator=(const ZipArchive&) = delete;
  const std::vector<ZipMember>& members() const noexcept { return members_; }
  // The member's bytes, decompressed: all of them (at most maxBytes, else BadInput before any
  // expansion), checked against the declared size and CRC.
  std::string extract(const ZipMember& m, uint64_t maxBytes) const;
  // Its first n bytes at most (expanding only those), e.g. to check a magic number.
  std::string extractPrefix(const ZipMember& m, uint64_t n) const;

 private:
  struct Discard {
    void operator()(zip* z) const noexcept;
  };
  std::string read(const ZipMember& m, uint64_t n, bool whole) const;
  std::string name_;
  std::unique_ptr<zip, Discard> archive_;  // freed also when the constructor throws
  std::vector<ZipMember> members_;
};

}  // namespace volcast::io
