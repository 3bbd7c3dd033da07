#include "io/zip_archive.h"

#include <algorithm>
#include <cstring>

#include "io/streams.h"
#include "volcast/error.h"

namespace volcast::io {

namespace {
uint32_t le32(const std::byte* p) {
  return uint32_t(p[0]) | (uint32_t(p[1]) << 8) | (uint32_t(p[2]) << 16) | (uint32_t(p[3]) << 24);
}
uint16_t le16(const std::byte* p) {
  return uint16_t(uint32_t(p[0]) | (uint32_t(p[1]) << 8));
}
}  // namespace

ZipArchive::ZipArchive(std::span<const std::byte> b, std::string name)
    : bytes_(b), name_(std::move(name)) {
  // End of central directory: 22 bytes + a comment of up to 65535 bytes at the end.
  if (b.size() < 22)
    throwBadInput(name_, "zip", "an end-of-central-directory record", "a short file");
  std::size_t eocd = std::string::npos;
  const std::size_t lowest = b.size() > 22 + 65535 ? b.size() - 22 - 65535 : 0;
  for (std::size_t i = b.size() - 22 + 1; i-- > lowest;) {
    if (le32(b.data() + i) == 0x06054b50) {
      eocd = i;
      break;
    }
  }
  if (eocd == std::string::npos) {
    throwBadInput(name_, "zip", "an end-of-central-directory record", "none (truncated?)");
  }
  const uint16_t entries = le16(b.data() + eocd + 10);
  const uint32_t cdSize = le32(b.data() + eocd + 12);
  const uint32_t cdOffset = le32(b.data() + eocd + 16);
  if (entries == 0xffff || cdOffset == 0xffffffffu) {
    throwBadInput(name_, "zip", "a classic zip (not zip64)", "a zip64 archive");
  }
  if (uint64_t(cdOffset) + cdSize > eocd) {
    throwBadInput(name_, "zip central directory", "inside the archive",
                  "offset " + std::to_string(cdOffset) + " + " + std::to_string(cdSize));
  }
  std::size_t p = cdOffset;
  for (uint16_t e = 0; e < entries; ++e) {
    if (p + 46 > eocd || le32(b.data() + p) != 0x02014b50) {
      throwBadInput(name_, "zip central directory", std::to_string(entries) + " entries",
                    "a broken entry " + std::to_string(e));
    }
    ZipMember m;
    const uint16_t flags = le16(b.data() + p + 8);
    m.method = le16(b.data() + p + 10);
    m.compressedSize = le32(b.data() + p + 20);
    m.size = le32(b.data() + p + 24);
    const uint16_t nameLen = le16(b.data() + p + 28);
    const uint16_t extraLen = le16(b.data() + p + 30);
    const uint16_t commentLen = le16(b.data() + p + 32);
    m.localHeaderOffset = le32(b.data() + p + 42);
    if (p + 46 + nameLen > eocd)
      throwBadInput(name_, "zip entry name", "inside the directory", "past it");
    m.name.assign(reinterpret_cast<const char*>(b.data() + p + 46), nameLen);
    if (flags & 1)
      throwBadInput(name_, "zip entry " + m.name, "an unencrypted member", "encryption");
    if (m.compressedSize == 0xffffffffu || m.size == 0xffffffffu) {
      throwBadInput(name_, "zip entry " + m.name, "a classic zip member", "zip64 sizes");
    }
    members_.push_back(std::move(m));
    p += 46 + std::size_t(nameLen) + extraLen + commentLen;
  }
}

std::string ZipArchive::extract(const ZipMember& m, uint64_t maxBytes) const {
  const std::string field = "zip member " + m.name;
  const std::size_t lh = std::size_t(m.localHeaderOffset);
  if (lh + 30 > bytes_.size() || le32(bytes_.data() + lh) != 0x04034b50) {
    throwBadInput(name_, field, "a local header", "a broken offset");
  }
  const std::size_t data = lh + 30 + le16(bytes_.data() + lh + 26) + le16(bytes_.data() + lh + 28);
  if (data > bytes_.size() || m.compressedSize > bytes_.size() - data) {
    throwBadInput(name_, field, std::to_string(m.compressedSize) + " bytes of data",
                  "the archive ending early");
  }
  if (m.size > maxBytes) {
    throwBadInput(name_, field, "at most " + std::to_string(maxBytes) + " bytes",
                  std::to_string(m.size));
  }
  const auto in = bytes_.subspan(data, std::size_t(m.compressedSize));
  if (m.method == 0) {
    if (m.size != m.compressedSize)
      throwBadInput(name_, field, "equal sizes (stored)", "different");
    return std::string(reinterpret_cast<const char*>(in.data()), in.size());
  }
  if (m.method != 8) {
    throwBadInput(name_, field, "stored or deflate compression",
                  "method " + std::to_string(m.method));
  }
  std::string out = inflateAll(in, std::min<uint64_t>(maxBytes, m.size), name_, field, true);
  if (out.size() != m.size) {
    throwBadInput(name_, field, std::to_string(m.size) + " bytes", std::to_string(out.size()));
  }
  return out;
}

}  // namespace volcast::io
