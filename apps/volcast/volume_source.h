// Where a command's volume comes from: a file (any format, raw with flags) or the demo phantom.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include "volcast/volume.h"

namespace volcast::cli {

struct VolumeSourceArgs {
  std::string file;  // empty: the built-in demo phantom
  std::string format;
  std::string dims, type, spacing, endian = "little";
  uint64_t headerBytes = 0;
  int demoSize = 256;
};

// Adds FILE and the raw/format/demo flags to a subcommand.
void addVolumeSourceOptions(CLI::App& cmd, VolumeSourceArgs& args);
// Loads it; NaN/Inf in float volumes are replaced (with a warning on stderr, and their count in
// *nonFinite when given).
std::shared_ptr<Volume> loadVolumeSource(const VolumeSourceArgs& args,
                                         uint64_t* nonFinite = nullptr);

}  // namespace volcast::cli
