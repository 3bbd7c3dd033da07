// libFuzzer target: one format's reader on arbitrary bytes (header parsing and the data decode
// it leads to). Only volcast::Error may come out; anything else (a crash, a sanitizer report, a
// foreign exception) is a bug. Allocations are capped so a header cannot ask for gigabytes.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "io/readers.h"
#include "volcast/error.h"

#ifndef VOLCAST_FUZZ_FORMAT
#error "define VOLCAST_FUZZ_FORMAT to the format name"
#endif

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<std::string> notes;
  volcast::LoadOptions options;
  options.notes = &notes;
  options.maxBytes = uint64_t(64) << 20;
  try {
    const volcast::Volume v = volcast::io::readFromMemory(
        VOLCAST_FUZZ_FORMAT, std::span(reinterpret_cast<const std::byte*>(data), size), options,
        "fuzz-input");
    (void)v.valueRange();  // touch every voxel: reads of unwritten memory show up under ASan
  } catch (const volcast::Error&) {
  }
  return 0;
}
