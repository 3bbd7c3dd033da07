#include "io/optional/vdb_layout.h"

#include <cstdint>
#include <cstring>
#include <string_view>

#include "volcast/error.h"

namespace volcast::io {

namespace {

// Format versions whose layout is checked (OpenVDB 2.0's node-mask compression onwards).
constexpr uint32_t kMinVersion = 222, kMaxVersion = 224;

class Cursor {
 public:
  Cursor(std::span<const std::byte> b, const std::string& file) : b_(b), file_(file) {}
  std::size_t pos() const noexcept { return pos_; }
  std::size_t size() const noexcept { return b_.size(); }
  void seek(std::size_t p) noexcept { pos_ = p; }
  void need(uint64_t n, const std::string& field) const {
    if (n > b_.size() - pos_) {
      throwBadInput(file_, field, std::to_string(n) + " more bytes at byte " + std::to_string(pos_),
                    "the file ending " + std::to_string(b_.size() - pos_) + " bytes later");
    }
  }
  template <class T>
  T get(const std::string& field) {
    need(sizeof(T), field);
    T v;
    std::memcpy(&v, b_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  void skip(uint64_t n, const std::string& field) {
    need(n, field);
    pos_ += std::size_t(n);
  }
  std::string_view string(const std::string& field) {
    const uint32_t n = get<uint32_t>(field + " length");
    need(n, field);
    const std::string_view s(reinterpret_cast<const char*>(b_.data()) + pos_, n);
    pos_ += n;
    return s;
  }
  // A count of items of at least minItemBytes each that the rest of the file can hold.
  uint32_t count(const std::string& field, uint64_t minItemBytes) {
    const int32_t n = get<int32_t>(field);
    if (n < 0 || uint64_t(n) * minItemBytes > b_.size() - pos_) {
      throwBadInput(file_, field,
                    "a count the remaining " + std::to_string(b_.size() - pos_) + " bytes can hold",
                    std::to_string(n));
    }
    return uint32_t(n);
  }
  const std::string& file() const noexcept { return file_; }

 private:
  std::span<const std::byte> b_;
  const std::string& file_;
  std::size_t pos_ = 0;
};

// name, type name, then the value as a sized block.
void checkMetadata(Cursor& c, const std::string& where) {
  const uint32_t n = c.count(where + " count", 12);
  for (uint32_t i = 0; i < n; ++i) {
    const std::string field = where + " " + std::to_string(i);
    c.string(field + " name");
    c.string(field + " type");
    c.skip(c.get<uint32_t>(field + " size"), field + " value");
  }
}

// Descriptor, then (at its grid position) compression, metadata and the transform's type.
void checkGrid(Cursor& c, uint32_t index, bool offsets) {
  const std::string g = "grid " + std::to_string(index);
  c.string(g + " name");
  c.string(g + " type");
  c.string(g + " instance parent");
  const int64_t gridPos = c.get<int64_t>(g + " position");
  const int64_t blockPos = c.get<int64_t>(g + " block position");
  const int64_t endPos = c.get<int64_t>(g + " end position");
  if (offsets && !(int64_t(c.pos()) == gridPos && gridPos <= blockPos && blockPos <= endPos &&
                   uint64_t(endPos) <= c.size())) {
    throwBadInput(
        c.file(), g + " offsets",
        "the grid at byte " + std::to_string(c.pos()) + ", its blocks and end inside the " +
            std::to_string(c.size()) + "-byte file, in order",
        std::to_string(gridPos) + ", " + std::to_string(blockPos) + ", " + std::to_string(endPos));
  }
  c.get<uint32_t>(g + " compression");
  checkMetadata(c, g + " metadata");
  c.string(g + " transform type");
  if (offsets) c.seek(std::size_t(endPos));
}

}  // namespace

void checkVdbLayout(std::span<const std::byte> bytes, const std::string& file) {
  Cursor c(bytes, file);
  if (c.get<int64_t>("magic") != 0x56444220) {
    throwBadInput(file, "magic", "an OpenVDB file (0x56444220)", "other bytes");
  }
  const uint32_t version = c.get<uint32_t>("file version");
  if (version < kMinVersion || version > kMaxVersion) {
    throwBadInput(
        file, "file version",
        std::to_string(kMinVersion) + ".." + std::to_string(kMaxVersion) + " (OpenVDB 2 and later)",
        std::to_string(version));
  }
  c.skip(8, "library version");
  const bool offsets = c.get<uint8_t>("grid offsets flag") != 0;
  c.skip(36, "UUID");
  checkMetadata(c, "file metadata");
  const uint32_t grids = c.count("grid count", 36);
  // Without offsets the grids follow one another with no way to skip a tree: the first is
  // checked, the trees are OpenVDB's to read (allocations bounded by what it reads).
  for (uint32_t i = 0; i < grids && (offsets || i == 0); ++i)
    checkGrid(c, i, offsets);
}

}  // namespace volcast::io
