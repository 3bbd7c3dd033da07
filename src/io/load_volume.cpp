// Format dispatch: by --format, else by extension, else by magic bytes.
#include <algorithm>
#include <filesystem>

#include "volcast/error.h"
#include "volcast/io.h"

namespace volcast {

Volume loadVolume(const std::string& path, const LoadOptions& options) {
  if (!std::filesystem::exists(path)) {
    throwBadInput(path, "file", "an existing volume file", "no such file or directory");
  }
  std::string format = options.format.value_or("");
  if (format.empty()) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    if (ext == ".raw" || ext == ".bin" || options.raw) format = "raw";
  }
  if (format == "raw") {
    if (!options.raw) {
      throw Error(ErrorKind::Usage,
                  path + ": raw volumes need --dims X,Y,Z and --type u8|u16|i16|f32");
    }
    return loadRaw(path, *options.raw);
  }
  throwBadInput(path, "format", "a supported volume format (raw with --dims/--type)",
                format.empty() ? "an unrecognised file" : "'" + format + "'");
}

}  // namespace volcast
