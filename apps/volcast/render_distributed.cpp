#include "render_distributed.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "mapped_source.h"
#include "volcast/distributed.h"
#include "volcast/error.h"
#include "volcast/input_file.h"
#include "volcast/io.h"
#include "volcast/mapped_volume.h"

namespace volcast::cli {

namespace {

std::string lowerExtension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  for (char& c : e)
    c = char(std::tolower(static_cast<unsigned char>(c)));
  return e;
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
    for (char& c : v)
      c = char(std::tolower(static_cast<unsigned char>(c)));
    if (v != "left-posterior-superior" && v != "lps") {
      throwBadInput(path, "space", "none or left-posterior-superior (to read in ranges)", v);
    }
  }
}

// A mapped view where the file is raw (with --dims/--type) or NRRD; none for other formats.
PartReaders readersFor(const VolumeSourceArgs& source) {
  PartReaders r;
  r.loadWhole = [source] { return *loadVolumeSource(source); };
  const bool raw = !source.dims.empty() || !source.type.empty();
  const std::string ext = lowerExtension(source.file);
  const bool nrrd = ext == ".nrrd" || ext == ".nhdr";
  if (!source.file.empty() && (source.format.empty() || raw) && (raw || nrrd)) {
    r.mapWhole = [source, nrrd] {
      if (nrrd) requireLoaderOrder(source.file);
      return *mapVolumeSource(source);
    };
  }
  return r;
}

void printReport(const DistributedJob& j, const MpiSession& s, const DistributedVolume& v,
                 const DistributedRenderer& renderer, const DistributedStats& st) {
  const std::string path = std::filesystem::absolute(j.output).string();
  std::printf("wrote %s\n  image %dx%d, %d ranks, backend %s (%s), render %.1f ms\n", path.c_str(),
              j.options.width, j.options.height, s.size(), renderer.backendName().c_str(),
              renderer.deviceName().c_str(), st.totalMs);
  if (!j.stats) return;
  std::printf(
      "  volume %s %lldx%lldx%lld %s, %d ghost layers; %s\n"
      "  local render %.2f..%.2f ms over ranks, composite %.2f ms (IceT %.2f ms, of which "
      "exchanges and blending %.2f ms; %s), finish "
      "%.2f ms\n  sent while compositing: %.1f KiB by the busiest rank, %.1f KiB in all\n",
      v.source.c_str(), (long long)v.whole.x, (long long)v.whole.y, (long long)v.whole.z,
      std::string(toString(v.type)).c_str(), v.ghost, v.reading.c_str(), st.renderMsMin,
      st.renderMsMax, st.compositeWallMs, st.icetMs, st.icetCompositeMs, st.strategy.c_str(),
      st.finishMs, st.bytesSentMax / 1024.0, st.bytesSentTotal / 1024.0);
}

int run(const MpiSession& s, const DistributedJob& j) {
  if (j.backend != Backend::Cpu) bindLocalGpu(s);  // before any CUDA call of this process
  RenderOptions o = j.options;
  const DistributedVolume v = distributeVolume(s, readersFor(j.source), ghostLayersFor(o));
  if (s.rank() == 0) {
    if (!v.ranged && !j.source.file.empty()) {
      std::fprintf(stderr, "volcast: note: %s: %s\n", v.source.c_str(), v.reading.c_str());
    }
    if (v.nonFinite && v.ranged) {
      std::fprintf(stderr,
                   "volcast: warning: %s: %llu NaN/Inf voxels treated as empty (set to the "
                   "minimum)\n",
                   v.source.c_str(), (unsigned long long)v.nonFinite);
    }
  }
  const Volume whole = v.wholeGeometry();
  if (o.mode == RenderMode::Iso) {
    TransferFunction tf = j.tf;
    if (!tf.window) tf.window = std::pair{float(v.range.min), float(v.range.max)};
    const auto [lo, hi] = tf.resolveWindow(whole);
    o.isoValue = std::isnan(j.iso) ? 0.5f * (lo + hi) : float(j.iso);
  }
  const Camera camera =
      Camera::orbit(whole, float(j.camera[0]), float(j.camera[1]),
                    j.camera.size() > 2 ? float(j.camera[2]) : 1.0f,
                    j.ortho ? Projection::Orthographic : Projection::Perspective, j.fov);
  DistributedRenderer renderer(s, j.backend);
  renderer.setVolume(std::make_shared<DistributedVolume>(v));
  DistributedStats st;
  const Image image = renderer.render(camera, j.tf, o, &st);
  if (s.rank() != 0) return 0;
  writeImage(j.output, image, j.bits);
  printReport(j, s, v, renderer, st);
  return 0;
}

}  // namespace

int renderDistributed(const DistributedJob& job) {
  if (!distributedBuilt()) {
    throw Error(ErrorKind::Runtime,
                "launched by an MPI launcher, but this build has no MPI support (configure with "
                "VOLCAST_MPI=ON; needs libopenmpi-dev and IceT: bash scripts/setup.sh)");
  }
  const MpiSession session;
  try {
    return run(session, job);
  } catch (const Error& e) {
    if (session.rank() == 0) throw;
    return exitCodeFor(e.kind());
  }
}

}  // namespace volcast::cli
