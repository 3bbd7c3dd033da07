// Volumes larger than host memory: a raw, NRRD or NIfTI file's voxels memory-mapped read-only
// and wrapped as a Volume without reading them. The kernel brings pages in when something reads
// them (a brick being packed for the GPU, the octree built once) and may drop them again, so the
// file can be larger than RAM. A read-only shared mapping is never charged against the memory
// commit limit (a private writable one is, and fails for files larger than RAM + swap).
//
// Only what can be used in place maps: raw encoding; u8, u16, i16 or f32 voxels; little-endian
// (or one-byte) data; voxels starting at an offset aligned to their size; index axes the loader
// keeps as they are (L, P, S; headers are read with the loader's own parsers). Anything else is
// refused with a message naming the field (load the file normally instead). The volume must not
// be written to.
#pragma once

#include <array>
#include <optional>
#include <string>

#include "volcast/io.h"
#include "volcast/volume.h"

namespace volcast {

// A headerless raw file: its size must equal headerBytes + dims x voxel size.
Volume mapRawVolume(const std::string& path, const RawParams& params);
// An NRRD file (.nrrd with its data attached, or a .nhdr naming a detached data file).
Volume mapNrrdVolume(const std::string& path);
// An uncompressed single-file NIfTI-1/2 (.nii) of one 3-D volume whose voxels the loader would
// use as stored: u8/u16/i16/f32, little-endian, no scl_slope, index axes already along L, P, S
// (the loader flips a RAS file's axes, which a view cannot). BadInput naming the field otherwise.
Volume mapNiftiVolume(const std::string& path);

// A file's voxels where they lie, and how the loader reorients them: stored axis a becomes the
// loaded volume's axis loadedAxis[a], reversed when flip[a] (voxel i along it is loaded at
// n - 1 - i). voxels has the file's dims and voxel order but the loaded volume's geometry
// (spacing, origin, direction, indexed by loaded axis); only a copy that reorients (the
// distributed parts, dist::copyPart) may read it.
struct OrientedView {
  OrientedView() = default;
  // A view the loader does not reorient (implicit: a mapped Volume is such a view).
  OrientedView(Volume v) : voxels(std::move(v)) {}
  Volume voxels;
  std::array<int, 3> loadedAxis{0, 1, 2};
  std::array<bool, 3> flip{false, false, false};
  bool identity() const noexcept {
    return loadedAxis == std::array<int, 3>{0, 1, 2} && !flip[0] && !flip[1] && !flip[2];
  }
  Dims loadedDims() const noexcept;
};
// mapNiftiVolume's rules, but a file the loader flips or permutes (RAS, the usual scanner
// order, or a sagittal acquisition) is taken too.
OrientedView mapNiftiOriented(const std::string& path);
// mapNrrdVolume's rules, but any axis-aligned frame is taken: space directions along the world
// axes in any order and sign, and the RAS/LAS/3D-left-handed spaces the loader turns into LPS.
OrientedView mapNrrdOriented(const std::string& path);
// .nrrd/.nhdr and .nii by name; anything else as raw, which needs `raw`.
Volume mapVolumeFile(const std::string& path, const std::optional<RawParams>& raw);

// A mapped file that shrank while mapped (another process truncated it) reads as zeros past
// its new end instead of raising SIGBUS; this throws BadInput naming such a file. Call it after
// rendering and before writing anything.
void checkMappedFilesIntact();

}  // namespace volcast
