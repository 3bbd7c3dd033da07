// DistributedRenderer: each rank renders its part's layer with a local Renderer, IceT
// composites the layers onto rank 0, rank 0 finishes the image (distributed.h).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "dist/collective.h"
#include "dist/icet_compositor.h"
#include "dist/kd_split.h"
#include "dist/layers.h"
#include "model/frame_setup.h"
#include "volcast/error.h"

namespace volcast {

namespace {

using Ms = std::chrono::duration<double, std::milli>;
using dist::collectively;

std::pair<float, float> windowOf(const TransferFunction& tf, const DistributedVolume& v) {
  return tf.window ? *tf.window : v.defaultWindow();
}

core::Vec3 toIndex(core::Vec3 world, const DistributedVolume& v, bool direction) {
  const core::Vec3 o =
      direction ? core::Vec3{} : core::make3(v.origin[0], v.origin[1], v.origin[2]);
  return core::make3((world.x - o.x) / v.spacing[0], (world.y - o.y) / v.spacing[1],
                     (world.z - o.z) / v.spacing[2]);
}

// Farthest corner of the whole volume's box from the eye.
double reachOf(const core::CameraFrame& c, const DistributedVolume& v) {
  std::array<double, 3> lo, hi;
  const int64_t n[3] = {v.whole.x, v.whole.y, v.whole.z};
  for (int a = 0; a < 3; ++a) {
    lo[size_t(a)] = v.origin[size_t(a)];
    hi[size_t(a)] = v.origin[size_t(a)] + double(n[a] - 1) * v.spacing[size_t(a)];
  }
  return volcast::reachOf(c, boxCorners(lo, hi));
}

// The world box this rank samples in (its cells and what a look-behind or rounding may add),
// unless the eye is in or next to it: then IceT takes every pixel.
void boundsOf(dist::CompositeRequest& r, const core::CameraFrame& c, const DistributedVolume& v,
              const RenderOptions& o) {
  const double margin = o.mode == RenderMode::Iso ? std::ceil(o.stepVoxels) + 1.0 : 1.0;
  const int64_t n[3] = {v.whole.x, v.whole.y, v.whole.z};
  const float eye[3] = {c.eye.x, c.eye.y, c.eye.z};
  bool eyeInside = !c.orthographic;
  for (size_t a = 0; a < 3; ++a) {
    const double lo = std::max(0.0, double(v.lattice.lo[a]) - margin);
    const double hi = std::min(double(n[a] - 1), double(v.lattice.hi[a]) + margin);
    r.bounds[2 * a] = v.origin[a] + lo * v.spacing[a];
    r.bounds[2 * a + 1] = v.origin[a] + hi * v.spacing[a];
    const double pad = v.spacing[a];
    eyeInside = eyeInside && eye[a] >= r.bounds[2 * a] - pad && eye[a] <= r.bounds[2 * a + 1] + pad;
  }
  r.bounded = !eyeInside;
}

int threadsPerRank(const RenderOptions& o, const MpiSession& s) {
  if (o.threads > 0) return o.threads;
  const int cores = int(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, cores / std::max(1, s.localSize()));
}

}  // namespace

struct DistributedRenderer::State {
  const MpiSession& session;
  std::unique_ptr<Renderer> local;
  std::shared_ptr<const DistributedVolume> volume;
  dist::Decomposition decomposition;
  std::unique_ptr<dist::IceTCompositor> compositor;
};

DistributedRenderer::DistributedRenderer(const MpiSession& session, Backend backend)
    : s_(std::make_unique<State>(State{session, nullptr, nullptr, {}, nullptr})) {
  if (backend != Backend::Cpu) bindLocalGpu(session);
  MPI_Comm comm = dist::commOf(session);
  s_->local = collectively(comm, [&] { return Renderer::create(backend); });
  s_->compositor = std::make_unique<dist::IceTCompositor>(comm);
}

DistributedRenderer::~DistributedRenderer() = default;

void DistributedRenderer::setVolume(std::shared_ptr<const DistributedVolume> volume) {
  MPI_Comm comm = dist::commOf(s_->session);
  collectively(comm, [&] {
    s_->decomposition = dist::splitKd(volume->whole, s_->session.size());
    s_->local->setVolume(volume->part);
  });
  s_->volume = std::move(volume);
}

Image DistributedRenderer::render(const Camera& camera, const TransferFunction& tf,
                                  const RenderOptions& options, DistributedStats* stats) {
  const auto start = std::chrono::steady_clock::now();
  const MpiSession& s = s_->session;
  MPI_Comm comm = dist::commOf(s);
  if (!s_->volume) throw Error(ErrorKind::Usage, "distributed render: setVolume was not called");
  const DistributedVolume& v = *s_->volume;
  RenderOptions o = options;
  o.threads = threadsPerRank(options, s);
  TransferFunction whole = tf;
  whole.window = windowOf(tf, v);
  const dist::LayerFrame lf = dist::layerFrame(whole, o, v.lattice, *whole.window);
  RenderStats rs;
  const Image layer =
      collectively(comm, [&] { return s_->local->render(camera, lf.tf, lf.options, &rs); });

  const auto rendered = std::chrono::steady_clock::now();
  const core::CameraFrame cf = makeCameraFrame(camera, o.width, o.height);
  dist::CompositeRequest req;
  req.layer = &layer;
  req.mode = o.mode;
  req.order = dist::visibilityOrder(s_->decomposition, toIndex(cf.eye, v, false),
                                    toIndex(cf.forward, v, true), cf.orthographic != 0);
  req.projection = screenProjection(cf, reachOf(cf, v));
  boundsOf(req, cf, v, o);
  // One rank: its layer is the composite (IceT would only copy it).
  const dist::CompositeResult cr =
      s.size() == 1 ? dist::CompositeResult{layer, 0.0, 0.0, 0, "none (1 rank)"}
                    : collectively(comm, [&] { return s_->compositor->composite(req); });

  const auto composited = std::chrono::steady_clock::now();
  Image image;
  if (s.rank() == 0) image = dist::finishComposite(cr.image, whole, o);
  const auto end = std::chrono::steady_clock::now();
  // Every rank takes part in the reductions, whether or not it asked for stats.
  double ms[2] = {rs.totalMs, -rs.totalMs}, reduced[2] = {0, 0};
  MPI_Reduce(ms, reduced, 2, MPI_DOUBLE, MPI_MAX, 0, comm);
  uint64_t bytes = cr.bytesSent, most = 0, total = 0;
  MPI_Reduce(&bytes, &most, 1, MPI_UINT64_T, MPI_MAX, 0, comm);
  MPI_Reduce(&bytes, &total, 1, MPI_UINT64_T, MPI_SUM, 0, comm);
  if (stats) {
    stats->ranks = s.size();
    stats->renderMsMax = reduced[0];
    stats->renderMsMin = -reduced[1];
    stats->icetMs = cr.icetMs;
    stats->icetCompositeMs = cr.compositeMs;
    stats->compositeWallMs = Ms(composited - rendered).count();
    stats->finishMs = Ms(end - composited).count();
    stats->totalMs = Ms(end - start).count();
    stats->bytesSentMax = most;
    stats->bytesSentTotal = total;
    stats->strategy = cr.strategy;
    stats->local = rs;
  }
  return image;
}

std::string DistributedRenderer::backendName() const {
  return s_->local->backendName();
}

std::string DistributedRenderer::deviceName() const {
  return s_->local->deviceName();
}

}  // namespace volcast
