// Reading volumes and writing images.
//
// World frame: every reader returns geometry in LPS millimetres (DICOM's frame: +x towards the
// patient's left, +y posterior, +z superior); RAS formats (NIfTI, MGH, NRRD "RAS") are converted.
// Voxels are reoriented into the renderer's axis-aligned frame: index axes are permuted and
// flipped so that each points along +x, +y, +z as nearly as possible, origin is the world
// position of the new voxel (0,0,0), and the remaining rotation (oblique files) is kept in
// Volume::direction. Data without an anatomical frame (most sci-vis files) keeps its axes.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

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
  // Where readers put notes (type conversions, repaired file defects, reorientation).
  // Null: each note is printed to stderr as "volcast: note: ...".
  std::vector<std::string>* notes = nullptr;
  // Ceiling for the voxel bytes (default: the machine's physical memory).
  std::optional<uint64_t> maxBytes;
  // OpenVDB: the grid to read (default: the first scalar float grid).
  std::string gridName;
  // 4-D files (NIfTI dim[4] > 1, NRRD with a time axis, MetaImage NDims = 4): the step to read
  // (default 0, with a note); only that step's bytes are read (volcast/series.h for all steps).
  std::optional<int64_t> timeStep;
};

// Any supported format, chosen by --format, else by extension, else by magic bytes (raw needs
// options.raw, a sidecar FILE.json, or dims and type in the file name like name_64x64x32_uint8).
// A folder is a DICOM series or a vtk.js HttpDataSetReader folder (index.json).
Volume loadVolume(const std::string& path, const LoadOptions& options = {});

// The format name loadVolume would use ("nrrd", "metaimage", "nifti", "mgh", "dicom", "vtk",
// "vti", "slc", "tiff", "vdb", "vtkjs", "raw"), or empty when unrecognised.
std::string detectVolumeFormat(const std::string& path, const LoadOptions& options = {});

struct FormatSupport {
  std::string name;        // as --format takes it
  std::string extensions;  // for help texts
  bool available = true;   // false: its optional library was not found at build time
  std::string library;     // the library it goes through, if any
};
std::vector<FormatSupport> volumeFormats();

// NRRD output (attached .nrrd, or .nhdr with a detached .raw / .raw.gz next to it), LPS space
// directions and origin from the volume's geometry.
// Written atomically (output_file.h); never over a file that was read. progress: a bar on stderr
// while it writes (a terminal only, slow writes only).
enum class NrrdEncoding { Raw, Gzip };
void writeNrrd(const std::string& path, const Volume& volume,
               NrrdEncoding encoding = NrrdEncoding::Gzip, bool progress = false);
// The files writeNrrd would write: path, and for a .nhdr its detached data file.
std::vector<std::string> nrrdOutputFiles(const std::string& path,
                                         NrrdEncoding encoding = NrrdEncoding::Gzip);

// 8-bit sRGB or 16-bit linear PNG, RGBA.
void writePng(const std::string& path, const Image& image, int bitDepth = 8);
// The same PNG file in memory (`what` names the image in messages).
std::vector<unsigned char> encodePng(const Image& image, int bitDepth = 8,
                                     const std::string& what = "image");
// Reads an 8-bit RGBA/RGB PNG back into linear float (golden tests).
Image readPng(const std::string& path);

// OpenEXR RGBA, linear, premultiplied (EXR's own convention); 32-bit float, or half when asked.
// Throws a Runtime error when volcast was built without OpenEXR (see exrAvailable()).
void writeExr(const std::string& path, const Image& image, bool half = false);
bool exrAvailable() noexcept;
// Reads an OpenEXR RGBA file (tests, tools).
Image readExr(const std::string& path);

// The image format an output path names by its extension: .png or .exr. Anything else is a
// Usage error naming the flag (never silently PNG); .exr without OpenEXR is a Runtime error.
enum class ImageFormat { Png, Exr };
ImageFormat imageFormatFor(const std::string& path, const std::string& flag = "-o");

// Render output by extension (imageFormatFor): OpenEXR (bitDepth 16: half, else float) or PNG
// with bitDepth 8 or 16. Every image writer writes atomically (output_file.h).
void writeImage(const std::string& path, const Image& image, int bitDepth = 8);

// What `volcast info` prints: value statistics of a volume.
struct VolumeSummary {
  ValueRange range;
  double mean = 0, stddev = 0;
  std::array<double, 5> percentiles{};  // 1, 25, 50, 75, 99 %: exact (nearest rank)
  std::vector<uint64_t> histogram;      // equal-width bins over range
  double threshold = 0;                 // the emptiness threshold used
  double fractionBelow = 0;             // voxels <= threshold / all voxels
  uint64_t nonFinite = 0;               // NaN / Inf voxels (float volumes)
};
// threshold: default min + 1 % of the range (the datasets README's "empty").
VolumeSummary summarizeVolume(const Volume& volume, int bins = 16,
                              std::optional<double> threshold = std::nullopt);

// The anatomical letters the index axes point towards, e.g. "LPS" or "RAI"; lower case marks an
// oblique axis (off its nearest world axis by more than ~1 degree).
std::string orientationCode(const std::array<float, 9>& direction);

}  // namespace volcast
