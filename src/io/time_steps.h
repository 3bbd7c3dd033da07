// 4-D files — NIfTI with dim[4] > 1, NRRD with a time axis, MetaImage with NDims = 4 — as
// where each 3-D step lies, so that step t is read alone: raw data by its byte range only,
// compressed data inflated from the stream's start up to the step (never the whole series in
// memory). Time is the slowest axis in all three formats.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "io/load_context.h"
#include "io/text_fields.h"
#include "io/volume_builder.h"
#include "volcast/error.h"

namespace volcast::io {

struct TimeStepLayout {
  VolumeSpec spec;        // one step: geometry, stored type, byte order, scaling
  int64_t steps = 1;      // along the slowest axis
  bool deflated = false;  // gzip/zlib parts (else raw bytes)
  struct Part {
    std::string path;
    uint64_t offset = 0;  // raw: the first data byte; deflated: where the stream starts
  };
  // The data, concatenated: every part decodes to the same number of bytes.
  std::vector<Part> parts;
  uint64_t skipDecoded = 0;  // deflated: decoded bytes before the voxels in each part
  std::string format;        // "nifti", "nrrd", "metaimage" (messages)

  uint64_t stepBytes() const noexcept;  // stored bytes of one step
  uint64_t partBytes() const noexcept;  // decoded voxel bytes of one part
};

// Most a header may take before the data (a header prefix is read, never the whole file).
constexpr std::size_t kMaxHeaderBytes = std::size_t(1) << 20;

// The 4-D layout of a file in a format that can hold time steps; nullopt for a 3-D file (and
// for formats without steps). Checks, before anything is read, that the files can hold every
// step (raw: their sizes; deflated: the ratio bound).
std::optional<TimeStepLayout> probeTimeSteps(const std::string& path, const std::string& format,
                                             const LoadContext& ctx);

// Step t (0-based) as a volume; reads only that step's bytes (raw parts by position).
Volume readTimeStep(const TimeStepLayout& layout, int64_t step, const LoadContext& ctx);

// Per format (time_steps.cpp dispatches); header is a prefix of the file of at most
// kMaxHeaderBytes, fileSize the whole file's size.
std::optional<TimeStepLayout> probeNrrdSteps(std::span<const std::byte> header, uint64_t fileSize,
                                             const LoadContext& ctx);
std::optional<TimeStepLayout> probeMetaImageSteps(std::span<const std::byte> header,
                                                  uint64_t fileSize, const LoadContext& ctx);
std::optional<TimeStepLayout> probeNiftiSteps(std::span<const std::byte> header, uint64_t fileSize,
                                              const LoadContext& ctx);

// A text header parsed from the prefix by parse(text, path); nullopt when it fails where the
// header may run on past the prefix (the full reader reports that), else its error.
template <class Parse>
auto parseHeaderPrefix(std::span<const std::byte> header, uint64_t fileSize,
                       const std::string& path, Parse parse)
    -> std::optional<decltype(parse(std::string_view{}, path))> {
  const std::string_view text = asText(header);
  try {
    return parse(text, path);
  } catch (const Error&) {
    if (header.size() < fileSize) return std::nullopt;
    throw;
  }
}

// A file's size through the input guard (a regular file, recorded as an input).
uint64_t inputFileSize(const std::string& path, const std::string& field);
// Checks that raw parts hold their bytes and that the series is plausible for the files' sizes
// (shared by the probes once they have filled the layout).
void checkTimeStepLayout(const TimeStepLayout& layout, const std::string& header);

}  // namespace volcast::io
