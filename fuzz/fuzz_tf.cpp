// libFuzzer target: a transfer function from JSON (TF files, the viewer's tf messages): the
// nesting bound, nlohmann's parser and the validation of every field. Only volcast::Error may
// come out.
#include <cstddef>
#include <cstdint>
#include <string>

#include "volcast/error.h"
#include "volcast/transfer_function.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const volcast::TransferFunction tf = volcast::TransferFunction::fromJson(
        std::string(reinterpret_cast<const char*>(data), size), "fuzz-input");
    (void)tf.evaluate(0.5f);
  } catch (const volcast::Error&) {
  }
  return 0;
}
