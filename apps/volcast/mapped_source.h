// --mmap: the command's volume memory-mapped read-only instead of loaded (raw with the raw
// flags, or NRRD), for volumes larger than host memory (include/volcast/mapped_volume.h).
#pragma once

#include <memory>

#include "volcast/volume.h"
#include "volume_source.h"

namespace volcast::cli {

std::shared_ptr<Volume> mapVolumeSource(const VolumeSourceArgs& args);

}  // namespace volcast::cli
