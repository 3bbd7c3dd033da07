// fileReaders (volcast/distributed.h): where a volume file's parts come from. MPI-free.
#include <cctype>
#include <filesystem>

#include "volcast/distributed.h"
#include "volcast/error.h"
#include "volcast/mapped_volume.h"

namespace volcast {

namespace {

std::string lowerCase(std::string s) {
  for (char& c : s)
    c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

PartReaders fileReaders(const std::string& path, const LoadOptions& options) {
  PartReaders r;
  r.loadWhole = [path, options] { return loadVolume(path, options); };
  const std::string ext = lowerCase(std::filesystem::path(path).extension().string());
  const bool raw = options.raw.has_value();  // raw parameters: the file is read as raw
  const bool nrrd = !raw && (ext == ".nrrd" || ext == ".nhdr"), nifti = !raw && ext == ".nii";
  if ((!options.format || raw) && (raw || nrrd || nifti)) {
    // Files the loader reorients too (RAS, sagittal): the parts are copied reoriented.
    r.mapWhole = [path, nrrd, nifti, raw = options.raw]() -> OrientedView {
      if (nifti) return mapNiftiOriented(path);
      if (nrrd) return mapNrrdOriented(path);
      return mapRawVolume(path, *raw);
    };
  }
  return r;
}

}  // namespace volcast
