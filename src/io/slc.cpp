// VolVis SLC: ASCII header (magic 11111, dims, bits, voxel size, compression), an RGB icon,
// then one (optionally run-length encoded) 8-bit slice after another. A slice that decodes
// short (embryo.slc: 65535 of 65536 bytes each) is zero-filled and noted, never left undefined.
#include <algorithm>
#include <cctype>
#include <cstring>
#include <vector>

#include "io/readers.h"
#include "io/text_fields.h"
#include "io/volume_builder.h"
#include "volcast/error.h"

namespace volcast::io {

namespace {

class Scanner {
 public:
  Scanner(std::span<const std::byte> b, std::string file) : b_(b), file_(std::move(file)) {}
  int64_t integer(const std::string& field) {
    const std::string_view t = token(field);
    const auto v = parseInt(t);
    if (!v) throwBadInput(file_, field, "an integer", quote(t));
    return *v;
  }
  double number(const std::string& field) {
    const std::string_view t = token(field);
    const auto v = parseDouble(t);
    if (!v) throwBadInput(file_, field, "a number", quote(t));
    return *v;
  }
  void expect(char c, const std::string& field) {
    skipSpace();
    if (pos_ >= b_.size() || char(b_[pos_]) != c) {
      throwBadInput(file_, field, std::string("'") + c + "'",
                    pos_ >= b_.size() ? "the end of the file" : quote(token(field)));
    }
    ++pos_;
  }
  std::size_t pos() const noexcept { return pos_; }
  void advance(std::size_t n) noexcept { pos_ += n; }
  std::size_t left() const noexcept { return b_.size() - pos_; }

 private:
  void skipSpace() {
    while (pos_ < b_.size() && std::isspace((unsigned char)b_[pos_]))
      ++pos_;
  }
  std::string_view token(const std::string& field) {
    skipSpace();
    const std::size_t start = pos_;
    while (pos_ < b_.size() && !std::isspace((unsigned char)b_[pos_]) && pos_ - start < 64)
      ++pos_;
    if (pos_ == start) throwBadInput(file_, field, "a value", "the end of the file");
    return {reinterpret_cast<const char*>(b_.data()) + start, pos_ - start};
  }
  std::span<const std::byte> b_;
  std::string file_;
  std::size_t pos_ = 0;
};

// VolVis RLE: a count byte c; c & 0x7f = run length (0 ends the slice); high bit set: that many
// literal bytes follow, else one byte repeated. Returns the bytes written (<= out.size()).
std::size_t decodeRle(std::span<const std::byte> in, std::span<std::byte> out) {
  std::size_t i = 0, o = 0;
  while (i < in.size()) {
    const unsigned c = unsigned(in[i++]);
    const std::size_t run = c & 0x7f;
    if (run == 0) break;
    const std::size_t room = out.size() - o;
    if (c & 0x80) {
      const std::size_t n = std::min({run, in.size() - i, room});
      std::memcpy(out.data() + o, in.data() + i, n);
      i += run;
      o += n;
    } else {
      if (i >= in.size()) break;
      const std::byte v = in[i++];
      const std::size_t n = std::min(run, room);
      std::memset(out.data() + o, int(v), n);
      o += n;
    }
    if (o == out.size() && i < in.size() && unsigned(in[i]) != 0) {
      // More runs than the slice holds: stop at its size (the excess is ignored).
      break;
    }
  }
  return o;
}

}  // namespace

Volume readSlc(const std::shared_ptr<MappedFile>& f, const LoadContext& ctx) {
  const std::string& file = ctx.path;
  Scanner s(f->bytes(), file);
  if (s.integer("magic") != 11111) throwBadInput(file, "magic", "11111", "another number");
  int64_t dims[3];
  for (auto& d : dims)
    d = s.integer("dimensions");
  checkDims(file, "dimensions", dims, 3);
  const int64_t bits = s.integer("bits per voxel");
  if (bits != 8) throwBadInput(file, "bits per voxel", "8", std::to_string(bits));
  std::array<double, 3> spacing{};
  for (auto& v : spacing)
    v = s.number("voxel size");
  s.integer("unit type");
  s.integer("data origin");
  s.integer("data modification");
  const int64_t compression = s.integer("compression");
  if (compression != 0 && compression != 1) {
    throwBadInput(file, "compression", "0 (none) or 1 (run-length)", std::to_string(compression));
  }
  const int64_t iconW = s.integer("icon width"), iconH = s.integer("icon height");
  if (iconW < 0 || iconH < 0 || iconW > 4096 || iconH > 4096) {
    throwBadInput(file, "icon size", "0..4096 x 0..4096",
                  std::to_string(iconW) + "x" + std::to_string(iconH));
  }
  s.expect('X', "icon size");
  const std::size_t iconBytes = std::size_t(iconW * iconH * 3);
  if (s.left() < iconBytes) {
    throwBadInput(file, "icon", std::to_string(iconBytes) + " bytes", "the file ending early");
  }
  s.advance(iconBytes);

  VolumeSpec spec;
  spec.geometry.dims = {dims[0], dims[1], dims[2]};
  spec.geometry.spacing = spacing;
  spec.geometry.spacingField = "voxel size";
  spec.dimsField = "dimensions";
  // RLE: every 2 bytes give at most 127 voxels.
  spec.maxDecodedBytes = (long double)f->size() * (compression ? 64 : 1);
  spec.dataWhat = compression ? "run-length data" : "raw slices";
  VolumeBuilder b(spec, ctx);
  const std::size_t sliceBytes = std::size_t(dims[0] * dims[1]);
  std::vector<std::byte> slice(sliceBytes);
  Progress progress = ctx.progress(f->size());
  int64_t shortSlices = 0;
  const auto bytes = f->bytes();
  for (int64_t z = 0; z < dims[2]; ++z) {
    const std::string field = "slice " + std::to_string(z);
    const int64_t size = s.integer(field + " size");
    s.expect('X', field + " size");
    if (size < 0 || uint64_t(size) > s.left()) {
      throwBadInput(file, field + " size",
                    "at most the " + std::to_string(s.left()) + " bytes left in the file",
                    std::to_string(size));
    }
    const auto in = bytes.subspan(s.pos(), std::size_t(size));
    s.advance(std::size_t(size));
    std::size_t got;
    if (compression) {
      got = decodeRle(in, slice);
    } else {
      got = std::min(sliceBytes, in.size());
      if (got > 0) std::memcpy(slice.data(), in.data(), got);
    }
    if (got < sliceBytes) {
      std::memset(slice.data() + got, 0, sliceBytes - got);
      ++shortSlices;
    }
    b.writer().push(slice);
    progress.update(s.pos());
  }
  if (shortSlices > 0) {
    ctx.note(std::to_string(shortSlices) + " of " + std::to_string(dims[2]) +
             " slices decode short of " + std::to_string(sliceBytes) +
             " bytes; their missing voxels are set to 0");
  }
  return b.finish();
}

}  // namespace volcast::io
