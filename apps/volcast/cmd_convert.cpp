// volcast convert: any readable volume to NRRD (raw or gzip), so data can be normalised once
// (geometry in LPS, voxels reoriented, types converted) and loaded fast afterwards.
#include <cstdio>
#include <filesystem>

#include "commands.h"
#include "volcast/error.h"
#include "volcast/io.h"
#include "volcast/output_file.h"
#include "volume_source.h"

namespace volcast::cli {

namespace {

struct ConvertArgs {
  VolumeSourceArgs source;
  std::string output;
  std::string encoding = "gzip";
};

int runConvert(const ConvertArgs& a) {
  const std::string ext = outputExtension(a.output);
  if (ext != ".nrrd" && ext != ".nhdr") {
    throw Error(ErrorKind::Usage,
                "OUTPUT: expected a .nrrd or .nhdr path, found '" + a.output + "'");
  }
  const NrrdEncoding encoding = a.encoding == "raw" ? NrrdEncoding::Raw : NrrdEncoding::Gzip;
  // Checked before loading, and once loaded against every file read (detached data included).
  const auto checkOutputs = [&] {
    const auto files = nrrdOutputFiles(a.output, encoding);
    for (std::size_t i = 0; i < files.size(); ++i)
      checkOutputPath(files[i], i == 0 ? "OUTPUT" : "OUTPUT's detached data file");
  };
  checkOutputs();
  std::shared_ptr<Volume> v = loadVolumeSource(a.source);
  checkOutputs();
  writeNrrd(a.output, *v, encoding, !a.source.quiet);
  const Dims d = v->dims();
  std::printf("wrote %s\n  %lldx%lldx%lld %s, %s encoding\n",
              std::filesystem::absolute(a.output).string().c_str(), (long long)d.x, (long long)d.y,
              (long long)d.z, std::string(toString(v->type())).c_str(), a.encoding.c_str());
  return 0;
}

void addConvertCommand(CLI::App& app, CommandAction& action) {
  auto args = std::make_shared<ConvertArgs>();
  CLI::App* cmd = app.add_subcommand("convert", "Convert a volume to NRRD (raw or gzip)");
  addVolumeSourceOptions(*cmd, args->source);
  cmd->add_option("OUTPUT", args->output, "Output .nrrd (attached) or .nhdr (detached data)")
      ->required();
  cmd->add_option("--encoding", args->encoding, "raw | gzip")
      ->check(CLI::IsMember({"raw", "gzip"}))
      ->capture_default_str();
  addQuietFlag(*cmd, args->source.quiet);
  cmd->callback([&action, args] { action = [args] { return runConvert(*args); }; });
}

const CommandRegistration kRegisterConvert(30, addConvertCommand);

}  // namespace

}  // namespace volcast::cli
