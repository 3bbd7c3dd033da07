#include "volume_source.h"

#include <cstdio>

#include "arg_parsing.h"
#include "volcast/error.h"
#include "volcast/phantom.h"

namespace volcast::cli {

namespace {

void addFormatOptions(CLI::App& cmd, VolumeSourceArgs& a) {
  cmd.add_option("--format", a.format, "Force the file format instead of detecting it");
  cmd.add_option("--dims", a.dims, "Raw files: dimensions X,Y,Z");
  cmd.add_option("--type", a.type, "Raw files: voxel type u8|u16|i16|f32");
  cmd.add_option("--spacing", a.spacing, "Raw files: voxel spacing X,Y,Z (default 1,1,1)");
  cmd.add_option("--endian", a.endian, "Raw files: little|big")
      ->check(CLI::IsMember({"little", "big"}));
  cmd.add_option("--header-bytes", a.headerBytes, "Raw files: bytes to skip before the voxels");
  cmd.add_option("--demo-size", a.demoSize, "Edge length of the demo phantom")
      ->check(CLI::Range(8, 1024));
}

}  // namespace

void addVolumeSourceOptions(CLI::App& cmd, VolumeSourceArgs& a) {
  cmd.add_option("FILE", a.file, "Volume file (omit for the built-in 3D Shepp-Logan phantom)");
  addFormatOptions(cmd, a);
}

void addSeriesSourceOptions(CLI::App& cmd, VolumeSourceArgs& a) {
  cmd.add_option("FILE", a.files,
                 "Volume file (omit for the built-in 3D Shepp-Logan phantom), or a time series: "
                 "several files, a quoted glob ('step_*.nrrd'), a folder of numbered files, or "
                 "a 4-D NIfTI, NRRD or MetaImage file")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->each([&a](const std::string& f) {
        if (a.file.empty()) a.file = f;
      });
  addFormatOptions(cmd, a);
}

void addQuietFlag(CLI::App& cmd, bool& quiet) {
  cmd.add_flag("-q,--quiet", quiet, "No progress bar (drawn only on a terminal anyway)");
}

LoadOptions loadOptionsFor(const VolumeSourceArgs& a) {
  LoadOptions opt;
  opt.progress = !a.quiet;
  if (!a.format.empty()) opt.format = a.format;
  if (a.dims.empty() && a.type.empty()) return opt;
  if (a.dims.empty() || a.type.empty()) {
    throw Error(ErrorKind::Usage, "raw volumes need both --dims X,Y,Z and --type");
  }
  RawParams raw;
  const auto d = parseIntegerList("--dims", a.dims, 3);
  raw.dims = {d[0], d[1], d[2]};  // zero, negative or absurd dims: the loader refuses them
  const auto t = parseVoxelType(a.type);
  if (!t) throw Error(ErrorKind::Usage, "--type: expected u8|u16|i16|f32, found '" + a.type + "'");
  raw.type = *t;
  if (!a.spacing.empty()) {
    const auto s = parseNumberList("--spacing", a.spacing, 3, 3);
    for (int i = 0; i < 3; ++i) {
      if (!(s[i] > 0)) throw Error(ErrorKind::Usage, "--spacing: expected positive values");
      raw.spacing[i] = float(s[i]);
    }
  }
  raw.endian = a.endian == "big" ? Endian::Big : Endian::Little;
  raw.headerBytes = a.headerBytes;
  opt.raw = raw;
  return opt;
}

void warnNonFinite(const std::string& source, uint64_t count) {
  if (count == 0) return;
  std::fprintf(stderr,
               "volcast: warning: %s: %llu NaN/Inf voxels treated as empty (set to the minimum)\n",
               source.c_str(), (unsigned long long)count);
}

std::shared_ptr<Volume> loadVolumeSource(const VolumeSourceArgs& a, uint64_t* nonFinite) {
  std::shared_ptr<Volume> v;
  if (a.file.empty()) {
    v = std::make_shared<Volume>(sheppLogan(a.demoSize));
  } else {
    v = std::make_shared<Volume>(loadVolume(a.file, loadOptionsFor(a)));
  }
  const uint64_t bad = v->replaceNonFinite();
  if (nonFinite) *nonFinite = bad;
  warnNonFinite(v->source, bad);
  return v;
}

}  // namespace volcast::cli
