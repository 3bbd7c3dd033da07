// The common tail of every reader: from what a header says (VolumeSpec) to an allocated,
// placed volume and the VoxelWriter that fills it, or a zero-copy view of mapped voxels.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "io/load_context.h"
#include "io/mapped_file.h"
#include "io/placement.h"
#include "io/stored_type.h"
#include "io/voxel_writer.h"
#include "volcast/io.h"

namespace volcast::io {

struct VolumeSpec {
  FileGeometry geometry;
  StoredType stored = StoredType::U8;
  Endian endian = Endian::Little;
  Scaling scaling;
  std::optional<std::pair<double, double>> storedRange;  // narrower than the type (DICOM bits)
  bool forceFloat = false;               // f32 whatever the type choice (per-slice scaling)
  std::string dimsField = "dimensions";  // header field named in messages
  // Upper bound on the stored bytes the data could decode to (file bytes x max ratio); checked
  // before allocating.
  long double maxDecodedBytes = 0;
  std::string dataWhat = "data";  // "gzip data", "raw data", for the plausibility message
};

class VolumeBuilder {
 public:
  // Validates dims and geometry, checks plausibility and the ceiling, allocates, adds notes.
  VolumeBuilder(const VolumeSpec& spec, const LoadContext& ctx);
  VoxelWriter& writer() noexcept { return *writer_; }
  uint64_t storedBytes() const noexcept;  // voxels x stored size, in file order
  // Checks every voxel was written (else "data: ... truncated"), sets the source name.
  Volume finish();

 private:
  VolumeSpec spec_;
  const LoadContext& ctx_;
  Volume volume_;
  std::unique_ptr<VoxelWriter> writer_;
};

// Validates a dims triple from a header (positive, below 2^31) with the header's field name.
void checkDims(const std::string& file, const std::string& field, const int64_t* dims, int n);

// When the file holds the voxels exactly as the volume would (same type, axis-aligned, no
// scaling; swapped in place when big-endian), wraps the mapping at offset: no copy at all.
std::optional<Volume> tryWrapMapped(const VolumeSpec& spec, const std::shared_ptr<MappedFile>& f,
                                    uint64_t offset, const LoadContext& ctx);

// What the in-place maps (nrrdInPlace, niftiInPlace) require of a parsed header, with the
// format's own field names for the messages: voxels the renderer reads as stored (u8, u16, i16
// or f32; one byte or little-endian) and, unless allowReorient, index axes the loader keeps. The
// voxel type and the placement; BadInput naming the field otherwise.
struct InPlaceFields {
  std::string type, endian, orientation;
  std::string directions;  // for placeAxisAligned's messages
};
std::pair<VoxelType, Placement> checkInPlace(const VolumeSpec& spec, const std::string& file,
                                             const InPlaceFields& fields, bool allowReorient);

}  // namespace volcast::io
