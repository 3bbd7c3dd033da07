#include "io/streams.h"

#include <algorithm>
#include <cstring>
#include <vector>

#include "io/text_fields.h"
#include "volcast/error.h"

namespace volcast::io {

std::string countText(long double n) {
  if (!(n >= 0)) return "?";
  if (n >= 1.8e19L) return ">= 1.8e19";
  return std::to_string((unsigned long long)n);
}

namespace {
std::string bytesText(long double b) {
  return countText(b) + " bytes";
}
}  // namespace

void checkPlausibleSize(const std::string& file, const std::string& field, long double needBytes,
                        long double haveBytes, double maxRatio, const std::string& what) {
  const long double limit = haveBytes * (long double)maxRatio + 64;
  if (needBytes > limit) {
    throwBadInput(file, field,
                  "dims that " + bytesText(haveBytes) + " of " + what + " can hold (at most " +
                      bytesText(limit) + ")",
                  "dims needing " + bytesText(needBytes));
  }
}

void ByteReader::skip(uint64_t n, const std::string& file, const std::string& field) {
  std::byte buf[1 << 14];
  uint64_t left = n;
  while (left > 0) {
    const std::size_t want = std::size_t(std::min<uint64_t>(left, sizeof buf));
    const std::size_t got = read(buf, want);
    left -= got;
    if (got < want) {
      throwBadInput(file, field, std::to_string(n) + " bytes to skip",
                    "the data ending after " + std::to_string(n - left));
    }
  }
}

std::size_t SpanReader::read(std::byte* dst, std::size_t n) {
  const std::size_t take = std::min(n, data_.size() - pos_);
  if (take == 0) return 0;  // an empty span may have a null data()
  std::memcpy(dst, data_.data() + pos_, take);
  pos_ += take;
  return take;
}

InflateReader::InflateReader(std::span<const std::byte> in, std::string file, std::string field,
                             bool raw)
    : in_(in), file_(std::move(file)), field_(std::move(field)), raw_(raw) {
  // 15 + 32: zlib or gzip header, detected; -15: raw deflate (zip members).
  if (inflateInit2(&z_, raw ? -15 : 15 + 32) != Z_OK) {
    throw Error(ErrorKind::Runtime, file_ + ": zlib could not start");
  }
}

InflateReader::~InflateReader() {
  inflateEnd(&z_);
}

std::size_t InflateReader::read(std::byte* dst, std::size_t n) {
  std::size_t out = 0;
  while (out < n && !ended_) {
    if (z_.avail_in == 0 && pos_ < in_.size()) {
      const std::size_t take = std::min<std::size_t>(in_.size() - pos_, 1u << 30);
      z_.next_in = reinterpret_cast<Bytef*>(const_cast<std::byte*>(in_.data() + pos_));
      z_.avail_in = uInt(take);
      pos_ += take;
    }
    const std::size_t want = std::min<std::size_t>(n - out, 1u << 30);
    z_.next_out = reinterpret_cast<Bytef*>(dst + out);
    z_.avail_out = uInt(want);
    const int rc = inflate(&z_, Z_NO_FLUSH);
    out += want - z_.avail_out;
    if (rc == Z_STREAM_END) {
      // Another gzip member may follow (concatenated .gz); anything else is trailing data.
      const std::size_t at = pos_ - z_.avail_in;
      if (!raw_ && in_.size() - at >= 2 && in_[at] == std::byte{0x1f} &&
          in_[at + 1] == std::byte{0x8b}) {
        inflateReset(&z_);
        continue;
      }
      ended_ = true;
      break;
    }
    if (rc == Z_BUF_ERROR && z_.avail_in == 0 && pos_ >= in_.size()) {
      throwBadInput(file_, field_, "a complete compressed stream",
                    "it truncated after " + std::to_string(in_.size()) + " compressed bytes");
    }
    if (rc != Z_OK && rc != Z_BUF_ERROR) {
      throwBadInput(file_, field_, "a valid zlib/gzip stream",
                    std::string("a corrupt one (zlib: ") + (z_.msg ? z_.msg : "error") + ")");
    }
  }
  return out;
}

namespace {
int base64Value(unsigned char c) noexcept {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+') return 62;
  if (c == '/') return 63;
  return -1;
}
}  // namespace

bool Base64Reader::fill() {
  int vals[4];
  int got = 0, pad = 0;
  while (got < 4 && pos_ < text_.size()) {
    const unsigned char c = (unsigned char)text_[pos_++];
    if (c == ' ' || c == '\n' || c == '\r' || c == '\t') continue;
    if (c == '=') {
      if (got < 2) {
        throwBadInput(file_, field_, "base64 text",
                      "misplaced '=' at character " + std::to_string(pos_ - 1));
      }
      vals[got++] = 0;
      ++pad;
      continue;
    }
    const int v = base64Value(c);
    if (v < 0 || pad > 0) {
      throwBadInput(file_, field_, "base64 text",
                    quote(std::string_view(reinterpret_cast<const char*>(&c), 1)) +
                        " at character " + std::to_string(pos_ - 1));
    }
    vals[got++] = v;
  }
  if (got == 0) return false;
  if (got == 1) {
    throwBadInput(file_, field_, "base64 text in groups of 4", "a dangling character at its end");
  }
  for (int i = got; i < 4; ++i) {  // unpadded tail
    vals[i] = 0;
    ++pad;
  }
  const uint32_t q = (uint32_t(vals[0]) << 18) | (uint32_t(vals[1]) << 12) |
                     (uint32_t(vals[2]) << 6) | uint32_t(vals[3]);
  pending_[0] = (unsigned char)(q >> 16);
  pending_[1] = (unsigned char)(q >> 8);
  pending_[2] = (unsigned char)q;
  pendingCount_ = 3 - pad;
  pendingPos_ = 0;
  return true;
}

std::size_t Base64Reader::read(std::byte* dst, std::size_t n) {
  std::size_t out = 0;
  while (out < n) {
    if (pendingPos_ >= pendingCount_) {
      if (!fill()) break;
      continue;
    }
    dst[out++] = std::byte{pending_[pendingPos_++]};
  }
  return out;
}

bool AsciiNumbers::next(double& v) {
  while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\n' || text_[pos_] == '\r' ||
                                 text_[pos_] == '\t' || text_[pos_] == ','))
    ++pos_;
  if (pos_ >= text_.size()) return false;
  std::size_t end = pos_;
  while (end < text_.size() && !(text_[end] == ' ' || text_[end] == '\n' || text_[end] == '\r' ||
                                 text_[end] == '\t' || text_[end] == ','))
    ++end;
  const auto token = text_.substr(pos_, end - pos_);
  const auto parsed = parseDouble(token);
  if (!parsed) throwBadInput(file_, field_, "ASCII numbers", quote(token));
  v = *parsed;
  pos_ = end;
  return true;
}

void pumpVoxels(ByteReader& reader, VoxelWriter& writer, uint64_t bytes, const std::string& file,
                const std::string& field, Progress* progress, uint64_t progressBase) {
  constexpr std::size_t kChunk = 1 << 20;
  std::vector<std::byte> buf(std::size_t(std::min<uint64_t>(bytes, kChunk)));
  uint64_t left = bytes;
  while (left > 0) {
    const std::size_t want = std::size_t(std::min<uint64_t>(left, kChunk));
    const std::size_t got = reader.read(buf.data(), want);
    writer.push({buf.data(), got});
    left -= got;
    if (progress) progress->update(progressBase + reader.consumed());
    if (got < want) {
      throwBadInput(file, field, std::to_string(bytes) + " bytes of voxel data",
                    std::to_string(bytes - left) + " (the data ends early)");
    }
  }
}

void pumpAscii(AsciiNumbers& numbers, VoxelWriter& writer, uint64_t count, const std::string& file,
               const std::string& field, Progress* progress) {
  constexpr std::size_t kChunk = 1 << 14;
  std::vector<double> buf(kChunk);
  uint64_t done = 0;
  while (done < count) {
    std::size_t n = 0;
    const std::size_t want = std::size_t(std::min<uint64_t>(count - done, kChunk));
    while (n < want && numbers.next(buf[n]))
      ++n;
    writer.pushValues({buf.data(), n});
    done += n;
    if (progress) progress->update(numbers.consumed());
    if (n < want) {
      throwBadInput(file, field, std::to_string(count) + " ASCII values",
                    std::to_string(done) + " (the data ends early)");
    }
  }
}

std::string inflateAll(std::span<const std::byte> in, uint64_t maxBytes, const std::string& file,
                       const std::string& field, bool raw) {
  InflateReader r(in, file, field, raw);
  std::string out;
  std::byte buf[1 << 15];
  for (;;) {
    const std::size_t got = r.read(buf, sizeof buf);
    if (out.size() + got > maxBytes) {
      throwBadInput(file, field, "at most " + std::to_string(maxBytes) + " decompressed bytes",
                    "more");
    }
    out.append(reinterpret_cast<const char*>(buf), got);
    if (got < sizeof buf) break;
  }
  return out;
}

}  // namespace volcast::io
