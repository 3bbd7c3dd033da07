#include "mapped_source.h"

#include <optional>

#include "arg_parsing.h"
#include "volcast/error.h"
#include "volcast/mapped_volume.h"

namespace volcast::cli {

std::shared_ptr<Volume> mapVolumeSource(const VolumeSourceArgs& a) {
  if (a.file.empty()) {
    throw Error(ErrorKind::Usage,
                "--mmap: needs a FILE (raw with --dims and --type, or .nrrd/.nhdr)");
  }
  std::optional<RawParams> raw;
  if (!a.dims.empty() || !a.type.empty()) {
    if (a.dims.empty() || a.type.empty()) {
      throw Error(ErrorKind::Usage, "raw volumes need both --dims X,Y,Z and --type");
    }
    RawParams p;
    const auto d = parseIntegerList("--dims", a.dims, 3);
    p.dims = {d[0], d[1], d[2]};
    const auto t = parseVoxelType(a.type);
    if (!t)
      throw Error(ErrorKind::Usage, "--type: expected u8|u16|i16|f32, found '" + a.type + "'");
    p.type = *t;
    if (!a.spacing.empty()) {
      const auto s = parseNumberList("--spacing", a.spacing, 3, 3);
      for (int i = 0; i < 3; ++i) {
        if (!(s[i] > 0)) throw Error(ErrorKind::Usage, "--spacing: expected positive values");
        p.spacing[i] = float(s[i]);
      }
    }
    p.endian = a.endian == "big" ? Endian::Big : Endian::Little;
    p.headerBytes = a.headerBytes;
    raw = p;
  }
  // Not scanned for NaN/Inf (that would read the whole file): NaN samples classify as the
  // bottom of the TF window.
  return std::make_shared<Volume>(mapVolumeFile(a.file, raw));
}

}  // namespace volcast::cli
