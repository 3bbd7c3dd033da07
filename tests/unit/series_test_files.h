// A synthetic time series for the series, movie and CLI tests: a Gaussian blob moving along x
// through a small u8 volume, written in every input form (per-step files for lists, globs and
// folders; 4-D NIfTI, NRRD and MetaImage files, raw and compressed).
#pragma once

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "io_test_util.h"
#include "volcast/io.h"
#include "volcast/phantom.h"

namespace volcast::seriestest {

constexpr int kSide = 32;  // small: every test stays far below a second

// Step t: the blob's centre at x = 8 + 3t, its peak 200 + 5t (so each step's range differs).
inline Volume blobStep(int t, int side = kSide) {
  const double cx = 8 + 3.0 * t, c = side / 2.0, peak = 200 + 5.0 * t;
  Volume v =
      fillVolume({side, side, side}, VoxelType::U8, "blob", [=](int64_t x, int64_t y, int64_t z) {
        const double r2 = (x - cx) * (x - cx) + (y - c) * (y - c) + (z - c) * (z - c);
        return peak * std::exp(-r2 / (2 * 4.0 * 4.0));
      });
  return v;
}

inline std::string voxelBytes(const Volume& v) {
  return std::string(reinterpret_cast<const char*>(v.data()), std::size_t(v.byteSize()));
}

// All steps' voxels, step after step (the 4-D files' data).
inline std::string seriesBytes(int steps) {
  std::string all;
  for (int t = 0; t < steps; ++t)
    all += voxelBytes(blobStep(t));
  return all;
}

inline std::string stepName(const iotest::TempDir& dir, const std::string& stem, int t,
                            const std::string& ext = ".nrrd") {
  char buf[32];
  std::snprintf(buf, sizeof buf, "_%03d", t);
  return dir.file(stem + buf + ext);
}

// A raw 3-D NRRD of a u8 or u16 volume (written directly: the tests rewrite steps in place, which
// writeNrrd refuses for files the process has read).
inline void writeStepNrrd(const std::string& path, const Volume& v) {
  const Dims d = v.dims();
  const std::string header =
      std::string("NRRD0004\ntype: ") + (v.type() == VoxelType::U8 ? "uint8" : "uint16") +
      "\ndimension: 3\nsizes: " + std::to_string(d.x) + " " + std::to_string(d.y) + " " +
      std::to_string(d.z) + "\nendian: little\nencoding: raw\n\n";
  iotest::writeBytes(path, header + voxelBytes(v));
}

// One raw NRRD per step: stem_000.nrrd, stem_001.nrrd, ...
inline std::vector<std::string> writeStepFiles(const iotest::TempDir& dir, const std::string& stem,
                                               int steps) {
  std::vector<std::string> files;
  for (int t = 0; t < steps; ++t) {
    files.push_back(stepName(dir, stem, t));
    writeStepNrrd(files.back(), blobStep(t));
  }
  return files;
}

// A 4-D NRRD: attached raw or gzip data, time the last axis.
inline std::string writeNrrd4d(const iotest::TempDir& dir, const std::string& name, int steps,
                               bool gzip) {
  const std::string data = seriesBytes(steps);
  const std::string header =
      "NRRD0004\ntype: uint8\ndimension: 4\nsizes: " + std::to_string(kSide) + " " +
      std::to_string(kSide) + " " + std::to_string(kSide) + " " + std::to_string(steps) +
      "\nkinds: domain domain domain time\nspacings: 1 1 1 NaN\n"
      "encoding: " +
      (gzip ? "gzip" : "raw") + "\n\n";
  const std::string path = dir.file(name);
  iotest::writeBytes(path, header + (gzip ? iotest::compress(data) : data));
  return path;
}

// A 4-D MetaImage: .mhd with a detached .raw, or .mha with LOCAL zlib data.
inline std::string writeMhd4d(const iotest::TempDir& dir, const std::string& stem, int steps,
                              bool compressed) {
  const std::string data = seriesBytes(steps);
  const std::string s = std::to_string(kSide);
  std::string header = "ObjectType = Image\nNDims = 4\nDimSize = " + s + " " + s + " " + s + " " +
                       std::to_string(steps) +
                       "\nElementSpacing = 1 1 1 1\nElementType = MET_UCHAR\n";
  if (compressed) {
    const std::string z = iotest::compress(data, false);
    header += "CompressedData = True\nCompressedDataSize = " + std::to_string(z.size()) +
              "\nElementDataFile = LOCAL\n";
    const std::string path = dir.file(stem + ".mha");
    iotest::writeBytes(path, header + z);
    return path;
  }
  header += "ElementDataFile = " + stem + ".raw\n";
  iotest::writeBytes(dir.file(stem + ".raw"), data);
  const std::string path = dir.file(stem + ".mhd");
  iotest::writeBytes(path, header);
  return path;
}

// A 4-D NIfTI-1 (.nii, or .nii.gz): dim = 4, 32, 32, 32, steps; uint8; vox_offset 352.
inline std::string writeNifti4d(const iotest::TempDir& dir, const std::string& name, int steps,
                                bool gzip) {
  std::string h(352, '\0');
  const auto put16 = [&](std::size_t off, int16_t v) { std::memcpy(&h[off], &v, 2); };
  const auto putf = [&](std::size_t off, float v) { std::memcpy(&h[off], &v, 4); };
  const int32_t size = 348;
  std::memcpy(&h[0], &size, 4);
  const int16_t dims[8] = {4, kSide, kSide, kSide, int16_t(steps), 1, 1, 1};
  for (int i = 0; i < 8; ++i)
    put16(40 + 2 * std::size_t(i), dims[i]);
  put16(70, 2);  // DT_UINT8
  put16(72, 8);
  for (int i = 0; i < 8; ++i)
    putf(76 + 4 * std::size_t(i), 1.0f);
  putf(108, 352.0f);
  put16(254, 1);  // sform: x and y reversed in RAS, so the LPS axes are the file's (no flips)
  putf(280, -1.0f);
  putf(280 + 20, -1.0f);
  putf(280 + 40, 1.0f);
  std::memcpy(&h[344], "n+1\0", 4);
  const std::string bytes = h + seriesBytes(steps);
  const std::string path = dir.file(name);
  iotest::writeBytes(path, gzip ? iotest::compress(bytes) : bytes);
  return path;
}

}  // namespace volcast::seriestest
