#include "mapped_source.h"

#include <optional>

#include "volcast/error.h"
#include "volcast/mapped_volume.h"

namespace volcast::cli {

std::shared_ptr<Volume> mapVolumeSource(const VolumeSourceArgs& a) {
  if (a.file.empty()) {
    throw Error(ErrorKind::Usage,
                "--mmap: needs a FILE (raw with --dims and --type, .nrrd/.nhdr or .nii)");
  }
  // Raw flags are read as loading reads them (nullopt: a .nrrd/.nhdr header gives the layout).
  const std::optional<RawParams> raw = loadOptionsFor(a).raw;
  // Not scanned for NaN/Inf (that would read the whole file): NaN samples classify as the
  // bottom of the TF window.
  return std::make_shared<Volume>(mapVolumeFile(a.file, raw));
}

}  // namespace volcast::cli
