// fileReaders (volcast/distributed.h): where a volume file's parts come from. MPI-free.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <sstream>

#include "volcast/distributed.h"
#include "volcast/error.h"
#include "volcast/input_file.h"
#include "volcast/mapped_volume.h"

namespace volcast {

namespace {

std::string lowerCase(std::string s) {
  for (char& c : s)
    c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The NRRD "space" field. The loader turns a right-handed anatomical frame (RAS, ...) into LPS,
// flipping axes; the mapped view keeps the file's order, so only a file without one or in LPS
// gives the loader's voxels when read in ranges.
void requireLoaderOrder(const std::string& path) {
  std::istringstream in(readInputFile(path, 1 << 20, "NRRD header").substr(0, 1 << 16));
  std::string line;
  while (std::getline(in, line) && !line.empty() && line != "\r") {
    if (line.rfind("space:", 0) != 0) continue;
    std::string v = line.substr(6);
    v.erase(std::remove_if(v.begin(), v.end(), [](char c) { return std::isspace(c); }), v.end());
    v = lowerCase(v);
    if (v != "left-posterior-superior" && v != "lps") {
      throwBadInput(path, "space", "none or left-posterior-superior (to read in ranges)", v);
    }
  }
}

}  // namespace

PartReaders fileReaders(const std::string& path, const LoadOptions& options) {
  PartReaders r;
  r.loadWhole = [path, options] { return loadVolume(path, options); };
  const std::string ext = lowerCase(std::filesystem::path(path).extension().string());
  const bool nrrd = ext == ".nrrd" || ext == ".nhdr";
  const bool raw = options.raw.has_value();
  if ((!options.format || raw) && (raw || nrrd || ext == ".nii")) {
    const bool nifti = ext == ".nii" && !raw;
    r.mapWhole = [path, nrrd, nifti, raw = options.raw]() -> FlippedView {
      if (nifti) return mapNiftiFlipped(path);  // RAS files too: the parts are copied flipped
      if (nrrd) requireLoaderOrder(path);
      return mapVolumeFile(path, raw);
    };
  }
  return r;
}

}  // namespace volcast
