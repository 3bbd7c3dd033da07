// The format readers behind loadVolume (one file each) and the in-memory entry for fuzzing.
#pragma once

#include <array>
#include <memory>
#include <span>
#include <string>

#include "io/load_context.h"
#include "io/mapped_file.h"
#include "io/placement.h"
#include "volcast/volume.h"

namespace volcast::io {

Volume readNrrd(const std::shared_ptr<MappedFile>& file, const LoadContext& ctx);

// Where an uncompressed file's voxels lie, when the loader would use them as stored (u8, u16,
// i16 or f32, little-endian or one byte, unscaled, one 3-D volume in one data file), up to a
// reorientation (placement.map) when allowReorient. BadInput naming the field that prevents it.
// mapNrrdVolume/mapNrrdOriented and mapNiftiVolume/mapNiftiOriented map them.
struct InPlaceVoxels {
  std::string dataPath;  // the file holding the voxels (a detached NRRD's data file)
  uint64_t offset = 0;   // where they start in it (not checked against its size)
  Dims stored;           // the file's dims, x fastest
  VoxelType type = VoxelType::U8;
  Placement placement;  // the loaded volume's dims and geometry; the file axes' map to them
};
InPlaceVoxels nrrdInPlace(const std::string& path, bool allowReorient);
Volume readMetaImage(const std::shared_ptr<MappedFile>& file, const LoadContext& ctx);
Volume readVtkLegacy(const std::shared_ptr<MappedFile>& file, const LoadContext& ctx);
Volume readVti(const std::shared_ptr<MappedFile>& file, const LoadContext& ctx);
Volume readSlc(const std::shared_ptr<MappedFile>& file, const LoadContext& ctx);
Volume readMgh(const std::shared_ptr<MappedFile>& file, const LoadContext& ctx);
// index.json of a vtk.js HttpDataSetReader folder (ctx.baseDir is the folder).
Volume readVtkJs(const std::shared_ptr<MappedFile>& indexJson, const LoadContext& ctx);
// Raw without flags: a FILE.json sidecar or dims and type in the file name.
Volume readRawDescribed(const std::string& path, const LoadContext& ctx);
// Raw with explicit parameters (flags).
Volume readRawWith(const std::shared_ptr<MappedFile>& file, const RawParams& p,
                   const LoadContext& ctx);

// Optional libraries (available when their VOLCAST_WITH_* is defined).
Volume readNifti(const std::shared_ptr<MappedFile>& file, const LoadContext& ctx);
InPlaceVoxels niftiInPlace(const std::string& path, bool allowReorient);

// A folder, one file of a series (its folder's series is read), or a .zip of DICOM files.
Volume readDicom(const std::string& path, const LoadContext& ctx);
Volume readDicomZip(const std::shared_ptr<MappedFile>& zip, const LoadContext& ctx);
Volume readTiff(const std::string& path, const LoadContext& ctx);
Volume readVdb(const std::shared_ptr<MappedFile>& file, const LoadContext& ctx);

// The format a file name's extension names ("nrrd", "raw", "vtkjs" for .json, ...), or empty.
std::string formatOfExtension(const std::string& path);

// Reads a format from memory: detached files are refused, no progress bar. For fuzzing and
// for tests of malformed input.
Volume readFromMemory(const std::string& format, std::span<const std::byte> bytes,
                      const LoadOptions& options, const std::string& name = "<memory>");

}  // namespace volcast::io
