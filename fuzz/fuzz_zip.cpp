// libFuzzer target: the zip reader used for zip'd DICOM series (libzip under our interface):
// the archive's directory, each member's first bytes and its whole content (capped at 1 MiB).
#include <cstddef>
#include <cstdint>
#include <span>

#include "io/zip_archive.h"
#include "volcast/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const volcast::io::ZipArchive zip(std::span(reinterpret_cast<const std::byte*>(data), size),
                                      "fuzz-input");
    for (const auto& m : zip.members()) {
      try {
        (void)zip.extractPrefix(m, 132);
        (void)zip.extract(m, 1 << 20);
      } catch (const volcast::Error&) {
      }
    }
  } catch (const volcast::Error&) {
  }
  return 0;
}
