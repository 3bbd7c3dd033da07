// Where a command's volume comes from: a file (any format, raw with flags) or the demo phantom.
// Commands that read series (render, info, animate) take FILE... (series_source.h).
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "volcast/io.h"
#include "volcast/volume.h"

namespace volcast::cli {

struct VolumeSourceArgs {
  std::string file;                // empty: the built-in demo phantom
  std::vector<std::string> files;  // FILE... of series commands (file is the first)
  std::string format;
  std::string dims, type, spacing, endian = "little";
  uint64_t headerBytes = 0;
  int demoSize = 256;
  bool quiet = false;  // --quiet: no progress bar
};

// Adds FILE and the raw/format/demo flags to a subcommand.
void addVolumeSourceOptions(CLI::App& cmd, VolumeSourceArgs& args);
// The same with FILE... (several files, a glob, a folder of numbered files or a 4-D file).
void addSeriesSourceOptions(CLI::App& cmd, VolumeSourceArgs& args);
// Adds --quiet (no progress bar) to a subcommand.
void addQuietFlag(CLI::App& cmd, bool& quiet);
// The load options the flags give (format, raw parameters, progress bar unless --quiet).
LoadOptions loadOptionsFor(const VolumeSourceArgs& args);
// Loads it; NaN/Inf in float volumes are replaced (with a warning on stderr, and their count in
// *nonFinite when given).
std::shared_ptr<Volume> loadVolumeSource(const VolumeSourceArgs& args,
                                         uint64_t* nonFinite = nullptr);
// The warning for replaced NaN/Inf voxels (nothing when count is 0).
void warnNonFinite(const std::string& source, uint64_t count);

}  // namespace volcast::cli
