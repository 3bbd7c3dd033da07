#include "io/optional/vdb_layout.h"

#include <cstdint>
#include <cstring>
#include <set>
#include <string_view>
#include <tuple>

#include "volcast/error.h"

namespace volcast::io {

namespace {

// Format versions whose layout is checked (OpenVDB 2.0's node-mask compression onwards).
constexpr uint32_t kMinVersion = 222, kMaxVersion = 224;
constexpr uint32_t kZip = 0x1, kActiveMask = 0x2, kBlosc = 0x4;  // io::COMPRESS_*
constexpr std::size_t kHeaderBytes = 8 + 4 + 8 + 1 + 36;         // through the UUID
constexpr std::size_t kPositionsBytes = 24;  // a descriptor ends with three int64 offsets

class Cursor {
 public:
  Cursor(std::span<const std::byte> b, const std::string& file) : b_(b), file_(file) {}
  std::size_t pos() const noexcept { return pos_; }
  std::size_t size() const noexcept { return b_.size(); }
  const std::string& file() const noexcept { return file_; }
  void seek(std::size_t p) noexcept { pos_ = p; }
  const std::byte* here() const noexcept { return b_.data() + pos_; }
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
    std::memcpy(&v, here(), sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  void skip(uint64_t n, const std::string& field) {
    need(n, field);
    pos_ += std::size_t(n);
  }
  std::string string(const std::string& field) {
    const uint32_t n = get<uint32_t>(field + " length");
    need(n, field);
    std::string s(reinterpret_cast<const char*>(here()), n);
    pos_ += n;
    return s;
  }
  // A count of items of at least minItemBytes each that the rest of the file can hold.
  uint64_t count(uint64_t n, const std::string& field, uint64_t minItemBytes) const {
    if (n * minItemBytes > b_.size() - pos_) {
      throwBadInput(file_, field,
                    "a count the remaining " + std::to_string(b_.size() - pos_) + " bytes can hold",
                    std::to_string(n));
    }
    return n;
  }

 private:
  std::span<const std::byte> b_;
  const std::string& file_;
  std::size_t pos_ = 0;
};

// The stored size of OpenVDB's fixed-size metadata types (their readers read that many bytes
// whatever the size field says), or 0.
std::size_t fixedMetadataBytes(const std::string& type) {
  static const std::pair<const char*, std::size_t> kTypes[] = {
      {"bool", 1},   {"int32", 4},  {"int64", 8},  {"float", 4},  {"double", 8}, {"vec2i", 8},
      {"vec2s", 8},  {"vec2d", 16}, {"vec3i", 12}, {"vec3s", 12}, {"vec3d", 24}, {"vec4i", 16},
      {"vec4s", 16}, {"vec4d", 32}, {"mat4s", 64}, {"mat4d", 128}};
  for (const auto& [name, bytes] : kTypes)
    if (type == name) return bytes;
  return 0;
}

// DelayedLoadMetadata ("file_delayed_load"): a count, then a mask and (unless marked absent by
// 0xffffffff) compressed sizes, each raw or blosc'd (a non-zero block size). OpenVDB sizes two
// arrays by the count: it must be one the file could need.
void checkDelayedLoad(Cursor& c, uint32_t size, const std::string& field) {
  const std::size_t end = c.pos() + size;
  if (size == 0) return;
  const uint32_t count = c.get<uint32_t>(field + " count");
  c.count(count, field + " count", 1);
  for (const uint64_t itemBytes : {1, 8}) {  // the mask, then the sizes (optional)
    if (itemBytes == 8 && c.pos() == end) break;
    const uint32_t packed = c.get<uint32_t>(field + " block size");
    if (itemBytes == 8 && packed == 0xffffffffu) continue;  // no compressed sizes stored
    c.skip(packed > 0 ? packed : uint64_t(count) * itemBytes, field + " block");
  }
  if (c.pos() != end) {
    throwBadInput(c.file(), field + " size", std::to_string(c.pos() - end + size),
                  std::to_string(size));
  }
}

// name, type name, then the value as a sized block (whose size must match a fixed-size type).
void checkMetadata(Cursor& c, const std::string& where) {
  const int32_t n = c.get<int32_t>(where + " count");
  c.count(n < 0 ? uint64_t(1) << 40 : uint64_t(n), where + " count", 12);
  for (int32_t i = 0; i < n; ++i) {
    const std::string field = where + " " + std::to_string(i);
    c.string(field + " name");
    const std::string type = c.string(field + " type");
    const uint32_t size = c.get<uint32_t>(field + " size");
    const std::size_t fixed = fixedMetadataBytes(type);
    if (fixed != 0 && size != fixed) {
      throwBadInput(c.file(), field + " size", std::to_string(fixed) + " (a " + type + ")",
                    std::to_string(size));
    }
    c.need(size, field + " value");
    if (type == "__delayedload") {
      checkDelayedLoad(c, size, field + " (delayed-load metadata)");
    } else {
      c.skip(size, field + " value");
    }
  }
}

// What the tree walk needs of a grid.
struct TreeFormat {
  uint32_t compression = 0;
  std::size_t valueBytes = 4;  // in memory (float, int32: 4, double: 8)
  std::size_t dataBytes = 4;   // stored: 2 for half floats
  std::string grid;            // "grid N" for messages
};

bool endsWith(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

// A node's mask: its bytes and how many bits are on.
struct Mask {
  const std::byte* bits;
  std::size_t bytes;
  std::size_t on() const noexcept {
    std::size_t n = 0;
    for (std::size_t i = 0; i < bytes; ++i)
      n += std::size_t(__builtin_popcount(unsigned(bits[i])));
    return n;
  }
  bool isOn(std::size_t i) const noexcept { return (unsigned(bits[i / 8]) >> (i % 8)) & 1u; }
};

Mask readMask(Cursor& c, std::size_t bits, const std::string& field) {
  const Mask m{c.here(), bits / 8};
  c.skip(bits / 8, field);
  return m;
}

// io::readCompressedValues: a metadata byte, inactive values, a selection mask, then the values
// (all, or the active ones), raw or as a zip/blosc block whose stated size must match.
void checkValues(Cursor& c, const TreeFormat& f, std::size_t count, const Mask& valueMask,
                 const std::string& node) {
  const std::string field = f.grid + " " + node + " values";
  const int8_t meta = c.get<int8_t>(field + " metadata");
  if (meta < 0 || meta > 6) {
    throwBadInput(c.file(), field + " metadata", "0..6", std::to_string(int(meta)));
  }
  if (meta == 2 || meta == 4 || meta == 5) c.skip(f.valueBytes, field + " inactive value");
  if (meta == 5) c.skip(f.valueBytes, field + " second inactive value");
  if (meta >= 3 && meta <= 5) c.skip(valueMask.bytes, field + " selection mask");
  const std::size_t stored = (f.compression & kActiveMask) && meta != 6 ? valueMask.on() : count;
  if (stored == 0 && f.dataBytes != f.valueBytes) return;  // half floats: nothing stored
  const uint64_t raw = uint64_t(stored) * f.dataBytes;
  if (!(f.compression & (kZip | kBlosc))) {
    c.skip(raw, field);
    return;
  }
  const int64_t n = c.get<int64_t>(field + " block size");
  if (n > 0) {
    c.skip(uint64_t(n), field + " compressed block");
  } else if (uint64_t(-(n + 1)) + 1 != raw) {  // -n without overflow
    throwBadInput(c.file(), field + " block size",
                  "-" + std::to_string(raw) + " (an uncompressed block of " +
                      std::to_string(stored) + " values)",
                  std::to_string(n));
  } else {
    c.skip(raw, field);
  }
}

// InternalNode::readTopology: child and value masks, the values, then each child. Returns the
// number of leaves below.
uint64_t checkInternal(Cursor& c, const TreeFormat& f, int log2Dim, int childLog2Dim) {
  const std::size_t bits = std::size_t(1) << (3 * log2Dim);
  const std::string node = "internal node (" + std::to_string(1 << log2Dim) + "^3)";
  const Mask children = readMask(c, bits, f.grid + " " + node + " child mask");
  const Mask values = readMask(c, bits, f.grid + " " + node + " value mask");
  checkValues(c, f, bits, values, node);
  uint64_t leaves = 0;
  for (std::size_t i = 0; i < bits; ++i) {
    if (!children.isOn(i)) continue;
    if (childLog2Dim == 3) {
      readMask(c, 512, f.grid + " leaf value mask");
      ++leaves;
    } else {
      leaves += checkInternal(c, f, childLog2Dim, 3);
    }
  }
  return leaves;
}

// Tree::readTopology and RootNode::readTopology: one buffer, the background, tiles, children.
uint64_t checkTopology(Cursor& c, const TreeFormat& f) {
  const int32_t buffers = c.get<int32_t>(f.grid + " buffer count");
  if (buffers != 1) throwBadInput(c.file(), f.grid + " buffer count", "1", std::to_string(buffers));
  c.skip(f.valueBytes, f.grid + " background");
  const uint64_t tiles = c.count(c.get<uint32_t>(f.grid + " root tile count"),
                                 f.grid + " root tile count", 12 + f.valueBytes + 1);
  const uint64_t children = c.count(c.get<uint32_t>(f.grid + " root child count"),
                                    f.grid + " root child count", 12 + 2 * 4096);
  c.skip(tiles * (12 + f.valueBytes + 1), f.grid + " root tiles");
  std::set<std::tuple<int32_t, int32_t, int32_t>> origins;
  uint64_t leaves = 0;
  for (uint64_t i = 0; i < children; ++i) {
    const int32_t x = c.get<int32_t>(f.grid + " root child origin"),
                  y = c.get<int32_t>(f.grid + " root child origin"),
                  z = c.get<int32_t>(f.grid + " root child origin");
    if ((x | y | z) & 4095 || !origins.insert({x, y, z}).second) {
      throwBadInput(c.file(), f.grid + " root child origin",
                    "distinct multiples of 4096 (one node per 4096^3 block)",
                    std::to_string(x) + "," + std::to_string(y) + "," + std::to_string(z));
    }
    leaves += checkInternal(c, f, 5, 4);
  }
  return leaves;
}

// The format of a scalar grid's tree from its type name, or nullopt.
bool scalarFormat(const std::string& type, TreeFormat& f) {
  const bool half = endsWith(type, "_HalfFloat");
  const std::string base = half ? type.substr(0, type.size() - 10) : type;
  if (base == "Tree_float_5_4_3")
    f.valueBytes = 4;
  else if (base == "Tree_double_5_4_3")
    f.valueBytes = 8;
  else if (base == "Tree_int32_5_4_3")
    f.valueBytes = 4;
  else
    return false;
  f.dataBytes = half && base != "Tree_int32_5_4_3" ? 2 : f.valueBytes;
  return true;
}

// Bytes of a linear transform's map after its type name (math::*Map::write).
std::size_t mapBytes(const std::string& type, const std::string& file, const std::string& grid) {
  if (type == "ScaleMap" || type == "UniformScaleMap") return 120;
  if (type == "ScaleTranslateMap" || type == "UniformScaleTranslateMap") return 144;
  if (type == "AffineMap" || type == "UnitaryMap") return 128;
  if (type == "TranslationMap") return 24;
  throwBadInput(file, grid + " transform", "a linear transform (scale, translate, affine)",
                "'" + type.substr(0, 64) + "'");
}

// A descriptor: names, then the grid, block and end offsets.
VdbGridEntry readDescriptor(Cursor& c, uint32_t index, bool offsets) {
  const std::string g = "grid " + std::to_string(index);
  VdbGridEntry e;
  e.begin = c.pos();
  e.name = c.string(g + " name");
  e.type = c.string(g + " type");
  e.instance = !c.string(g + " instance parent").empty();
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
  e.end = offsets ? std::size_t(endPos) : 0;
  return e;
}

// A scalar grid from its descriptor to its end; returns the byte after it.
std::size_t walkGrid(Cursor& c, const VdbGridEntry& e) {
  TreeFormat f;
  if (!scalarFormat(e.type, f)) {
    throwBadInput(c.file(), "grid " + e.name, "a scalar float, double or int32 grid",
                  "type " + e.type);
  }
  if (e.instance) {
    throwBadInput(c.file(), "grid " + e.name, "a grid with its own tree",
                  "an instance of another grid's tree");
  }
  f.grid = "grid " + e.name;
  c.seek(e.begin);
  for (int i = 0; i < 3; ++i)
    c.string(f.grid + " descriptor");
  c.skip(kPositionsBytes, f.grid + " descriptor");
  f.compression = c.get<uint32_t>(f.grid + " compression");
  checkMetadata(c, f.grid + " metadata");
  const std::string map = c.string(f.grid + " transform type");
  c.skip(mapBytes(map, c.file(), f.grid), f.grid + " transform");
  const uint64_t leaves = checkTopology(c, f);
  for (uint64_t i = 0; i < leaves; ++i) {
    const Mask m = readMask(c, 512, f.grid + " leaf value mask");
    checkValues(c, f, 512, m, "leaf");
  }
  if (e.end != 0 && c.pos() != e.end) {
    throwBadInput(c.file(), f.grid + " end position", std::to_string(e.end),
                  std::to_string(c.pos()) + " (where its last leaf ends)");
  }
  return c.pos();
}

}  // namespace

VdbLayout readVdbLayout(std::span<const std::byte> bytes, const std::string& file) {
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
  VdbLayout layout;
  layout.headerEnd = c.pos();
  const int32_t n = c.get<int32_t>("grid count");
  c.count(n < 0 ? uint64_t(1) << 40 : uint64_t(n), "grid count", 12 + kPositionsBytes);
  for (int32_t i = 0; i < n; ++i) {
    VdbGridEntry e = readDescriptor(c, uint32_t(i), offsets);
    if (!offsets) {  // grids follow one another: only a walk finds where one ends
      if (!isScalarVdbGrid(e)) break;
      e.end = walkGrid(c, e);
    }
    c.seek(e.end);
    layout.grids.push_back(std::move(e));
  }
  return layout;
}

bool isScalarVdbGrid(const VdbGridEntry& grid) {
  TreeFormat f;
  return scalarFormat(grid.type, f);
}

void checkVdbGrid(std::span<const std::byte> bytes, const VdbGridEntry& grid,
                  const std::string& file) {
  Cursor c(bytes, file);
  walkGrid(c, grid);
}

std::string vdbWithOneGrid(std::span<const std::byte> bytes, const VdbLayout& layout,
                           const VdbGridEntry& grid) {
  const char* b = reinterpret_cast<const char*>(bytes.data());
  std::string out(b, layout.headerEnd);
  const int32_t one = 1;
  out.append(reinterpret_cast<const char*>(&one), 4);
  const std::size_t begin = out.size();
  out.append(b + grid.begin, grid.end - grid.begin);
  // The descriptor's three offsets, moved by as much as the grid moved.
  const int64_t shift = int64_t(begin) - int64_t(grid.begin);
  uint32_t nameLen, typeLen, parentLen;
  std::size_t at = begin;
  std::memcpy(&nameLen, out.data() + at, 4);
  at += 4 + nameLen;
  std::memcpy(&typeLen, out.data() + at, 4);
  at += 4 + typeLen;
  std::memcpy(&parentLen, out.data() + at, 4);
  at += 4 + parentLen;
  for (int i = 0; i < 3; ++i, at += 8) {
    int64_t p;
    std::memcpy(&p, out.data() + at, 8);
    p += shift;
    std::memcpy(out.data() + at, &p, 8);
  }
  return out;
}

}  // namespace volcast::io
