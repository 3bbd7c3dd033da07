// Reading members of a .zip (stored or deflated; no zip64, no encryption): enough for a zip'd
// DICOM series. Every offset and size is checked against the archive before use.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace volcast::io {

struct ZipMember {
  std::string name;
  uint16_t method = 0;  // 0 stored, 8 deflate
  uint64_t compressedSize = 0, size = 0;
  uint64_t localHeaderOffset = 0;
  bool isDirectory() const { return !name.empty() && name.back() == '/'; }
};

class ZipArchive {
 public:
  // Parses the central directory; throws BadInput naming the archive and field.
  ZipArchive(std::span<const std::byte> bytes, std::string name);
  const std::vector<ZipMember>& members() const noexcept { return members_; }
  // The member's bytes, decompressed (at most maxBytes).
  std::string extract(const ZipMember& m, uint64_t maxBytes) const;

 private:
  std::span<const std::byte> bytes_;
  std::string name_;
  std::vector<ZipMember> members_;
};

}  // namespace volcast::io
