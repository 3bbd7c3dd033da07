// Helpers the I/O tests share: temporary folders, writing bytes and gzip, loading with notes
// captured, checking bad-input errors, and a small CPU render to prove a volume draws.
#pragma once

#include <gtest/gtest.h>
#include <zlib.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "volcast/error.h"
#include "volcast/io.h"
#include "volcast/renderer.h"

namespace volcast::iotest {

namespace fs = std::filesystem;

// A fresh folder under the system temp dir, removed with its contents at scope exit.
class TempDir {
 public:
  TempDir() {
    static std::mt19937_64 rng(std::random_device{}());
    path_ = fs::temp_directory_path() / ("volcast-io-" + std::to_string(rng()));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

inline void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), std::streamsize(bytes.size()));
  ASSERT_TRUE(bool(out)) << "cannot write " << path;
}

inline std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

template <class T>
std::string bytesOf(const std::vector<T>& v) {
  return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

// gzip (windowBits 31) or zlib (15) compression of bytes.
inline std::string compress(const std::string& in, bool gzip = true) {
  z_stream z{};
  deflateInit2(&z, 6, Z_DEFLATED, gzip ? 31 : 15, 8, Z_DEFAULT_STRATEGY);
  std::string out(deflateBound(&z, uLong(in.size())) + 64, '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
  z.avail_in = uInt(in.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = uInt(out.size());
  deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

// A gzip (or zlib) stream whose deflate data is replaced by 0xff bytes: the first block has the
// reserved type 3, so every inflater must reject it ("invalid block type").
inline std::string brokenDeflate(const std::string& compressed, bool gzip = true) {
  const std::size_t keep = gzip ? 10 : 2;
  return compressed.substr(0, keep) + std::string(compressed.size() - keep, '\xff');
}

// Loads with notes collected instead of printed.
inline Volume load(const std::string& path, std::vector<std::string>* notes = nullptr,
                   LoadOptions o = {}) {
  static thread_local std::vector<std::string> sink;
  o.notes = notes ? notes : &sink;
  o.progress = false;
  return loadVolume(path, o);
}

inline bool anyContains(const std::vector<std::string>& notes, const std::string& text) {
  for (const auto& n : notes)
    if (n.find(text) != std::string::npos) return true;
  return false;
}

// Runs f, expects a BadInput error whose message contains every one of parts (file, field, ...).
inline void expectBadInput(const std::function<void()>& f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "expected a BadInput error mentioning " << (parts.empty() ? "" : parts[0]);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput) << e.what();
    for (const auto& p : parts)
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos)
          << "message lacks '" << p << "': " << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected volcast::Error, got std::exception: " << e.what();
  }
}

inline bool formatAvailable(const std::string& name) {
  for (const auto& f : volumeFormats())
    if (f.name == name) return f.available;
  return false;
}

#define VOLCAST_REQUIRE_FORMAT(name)                                        \
  if (!volcast::iotest::formatAvailable(name)) {                            \
    GTEST_SKIP() << "volcast was built without the library for " << (name); \
  }

// A small CPU render (64x64, DVR, TF over the value range): fraction of pixels with alpha.
inline double renderCoverage(const Volume& v, int size = 64) {
  auto shared = std::make_shared<Volume>(
      Volume::wrap(v.dims(), v.type(), nullptr, const_cast<std::byte*>(v.data())));
  shared->spacing = v.spacing;
  shared->origin = v.origin;
  shared->direction = v.direction;
  auto r = Renderer::create(Backend::Cpu);
  r->setVolume(shared);
  RenderOptions o;
  o.width = o.height = size;
  o.background = {0, 0, 0, 0};
  o.stepVoxels = 1.0f;
  TransferFunction tf = TransferFunction::preset("grayscale");
  const ValueRange range = v.valueRange();
  tf.window = std::pair<float, float>{float(range.min), float(range.max)};
  const Image img = r->render(Camera::orbit(*shared, 30, 20), tf, o);
  int lit = 0;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x)
      if (img.at(x, y)[3] > 0.02f) ++lit;
  return double(lit) / (size * size);
}

// The world position (LPS) of output voxel (x,y,z): origin + D * (index * spacing).
inline std::array<double, 3> worldOf(const Volume& v, int64_t x, int64_t y, int64_t z) {
  const double idx[3] = {double(x), double(y), double(z)};
  std::array<double, 3> w{v.origin[0], v.origin[1], v.origin[2]};
  for (int r = 0; r < 3; ++r)
    for (int a = 0; a < 3; ++a)
      w[r] += double(v.direction[r * 3 + a]) * v.spacing[a] * idx[a];
  return w;
}

}  // namespace volcast::iotest
