#include "render_distributed.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "volcast/distributed.h"
#include "volcast/error.h"
#include "volcast/io.h"

namespace volcast::cli {

namespace {

// The file's readers (ranged where it is raw or NRRD), loading as every command loads (the demo
// phantom without a FILE, the progress bar, NaN/Inf replaced with a warning).
PartReaders readersFor(const VolumeSourceArgs& source) {
  PartReaders r;
  if (!source.file.empty()) r = fileReaders(source.file, loadOptionsFor(source));
  r.loadWhole = [source] { return *loadVolumeSource(source); };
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
    const auto [lo, hi] = j.tf.window ? *j.tf.window : v.defaultWindow();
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
