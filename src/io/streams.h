// Byte streams the readers decode voxels from (a span, zlib/gzip, base64, ASCII numbers) and
// the pump that feeds a VoxelWriter from them in bounded chunks.
#pragma once

#include <zlib.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "io/progress.h"
#include "io/voxel_writer.h"

namespace volcast::io {

// Deflate cannot expand more than ~1032:1; bounds for what a compressed file can hold.
constexpr double kMaxDeflateRatio = 1032.0;

// A byte or voxel count for messages (clamped: header-derived products can exceed 2^64).
std::string countText(long double n);

// Refuses a header whose voxels could not fit in the bytes the file has (before allocating):
// "file: field: expected at most N bytes of voxels (what), found dims needing M".
void checkPlausibleSize(const std::string& file, const std::string& field, long double needBytes,
                        long double haveBytes, double maxRatio, const std::string& what);

class ByteReader {
 public:
  virtual ~ByteReader() = default;
  // Reads up to n bytes; fewer only at the end of the data.
  virtual std::size_t read(std::byte* dst, std::size_t n) = 0;
  // Input bytes consumed so far (for progress).
  virtual uint64_t consumed() const noexcept = 0;
  // Skips n bytes; throws (naming field) when the data ends first.
  void skip(uint64_t n, const std::string& file, const std::string& field);
};

class SpanReader final : public ByteReader {
 public:
  explicit SpanReader(std::span<const std::byte> data) : data_(data) {}
  std::size_t read(std::byte* dst, std::size_t n) override;
  uint64_t consumed() const noexcept override { return pos_; }

 private:
  std::span<const std::byte> data_;
  std::size_t pos_ = 0;
};

// zlib or gzip (detected), concatenated gzip members included. A corrupt or truncated stream
// throws BadInput naming the file and field; trailing bytes after the stream are ignored.
class InflateReader final : public ByteReader {
 public:
  InflateReader(std::span<const std::byte> in, std::string file, std::string field,
                bool raw = false);
  ~InflateReader() override;
  InflateReader(const InflateReader&) = delete;
  InflateReader& operator=(const InflateReader&) = delete;
  std::size_t read(std::byte* dst, std::size_t n) override;
  uint64_t consumed() const noexcept override { return pos_; }
  bool ended() const noexcept { return ended_; }

 private:
  std::span<const std::byte> in_;
  std::string file_, field_;
  z_stream z_{};
  std::size_t pos_ = 0;  // input bytes handed to zlib
  bool ended_ = false, raw_;
};

// Base64 text (whitespace ignored; '=' padding may end a segment and a new one begin, as VTK
// writes a header and its data as separate runs).
class Base64Reader final : public ByteReader {
 public:
  Base64Reader(std::string_view text, std::string file, std::string field)
      : text_(text), file_(std::move(file)), field_(std::move(field)) {}
  std::size_t read(std::byte* dst, std::size_t n) override;
  uint64_t consumed() const noexcept override { return pos_; }
  // Bytes this text can decode to at most.
  uint64_t maxDecodedSize() const noexcept { return (text_.size() - pos_) / 4 * 3 + 3; }

 private:
  bool fill();  // decodes the next quad into pending_
  std::string_view text_;
  std::string file_, field_;
  std::size_t pos_ = 0;
  unsigned char pending_[3]{};
  int pendingCount_ = 0, pendingPos_ = 0;
};

// Whitespace-separated numbers (ASCII encodings).
class AsciiNumbers {
 public:
  AsciiNumbers(std::string_view text, std::string file, std::string field)
      : text_(text), file_(std::move(file)), field_(std::move(field)) {}
  // False at the end of the text; throws on a token that is not a number.
  bool next(double& v);
  std::size_t consumed() const noexcept { return pos_; }

 private:
  std::string_view text_;
  std::string file_, field_;
  std::size_t pos_ = 0;
};

// Feeds exactly `bytes` stored bytes from the reader into the writer; throws
// "file: field: expected N bytes of voxel data, found M" when the data ends early.
void pumpVoxels(ByteReader& reader, VoxelWriter& writer, uint64_t bytes, const std::string& file,
                const std::string& field, Progress* progress = nullptr, uint64_t progressBase = 0);
// The same for ASCII numbers: exactly `count` values.
void pumpAscii(AsciiNumbers& numbers, VoxelWriter& writer, uint64_t count, const std::string& file,
               const std::string& field, Progress* progress = nullptr);

// Whole zlib/gzip decompression into a buffer of at most maxBytes (small payloads: headers,
// zip members); throws when the output would exceed maxBytes.
std::string inflateAll(std::span<const std::byte> in, uint64_t maxBytes, const std::string& file,
                       const std::string& field, bool raw = false);

}  // namespace volcast::io
