// Reading volumes and writing images.
#pragma once

#include <array>
#include <optional>
#include <string>

#include "volcast/image.h"
#include "volcast/volume.h"

namespace volcast {

enum class Endian { Little, Big };

struct RawParams {
  Dims dims;
  VoxelType type = VoxelType::U8;
  std::array<float, 3> spacing{1, 1, 1};
  Endian endian = Endian::Little;
  uint64_t headerBytes = 0;  // bytes to skip at the start of the file
};

// A headerless raw file; its size must equal headerBytes + dims x voxel size.
Volume loadRaw(const std::string& path, const RawParams& params);

struct LoadOptions {
  std::optional<std::string> format;  // override detection by extension/magic
  std::optional<RawParams> raw;       // for raw files
  bool progress = true;               // progress bar on a terminal for slow loads
};

// Any supported format, chosen by extension and magic bytes (raw needs options.raw).
Volume loadVolume(const std::string& path, const LoadOptions& options = {});

// 8-bit sRGB or 16-bit linear PNG, RGBA.
void writePng(const std::string& path, const Image& image, int bitDepth = 8);
// Reads an 8-bit RGBA/RGB PNG back into linear float (golden tests).
Image readPng(const std::string& path);

}  // namespace volcast
